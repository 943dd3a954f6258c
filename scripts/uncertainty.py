"""How sure is the answer: uncertainty bands and Sobol indices of a crater run.

    scripts/uncertainty PRM --table TABLE.csv --out DIR [--samples N]
        [--method sobol|bands] [--seed S] [--jobs J] [--set "Sub/Entry=value"]...
    scripts/uncertainty --model ishigami --table prm/uncertainty/ishigami.csv --out DIR

From a parameter file and a table of uncertain inputs (prm/uncertainty/*.csv:
entry, distribution, a, b, source), draw Saltelli's design from one scrambled
Sobol sequence (seeded): two samples A and B of N points each (N a power of
two) and, for --method sobol, the N (d + 2) points A, B and A with column i
from B for each of the d inputs. Every point is one crater run (through
scripts/sweep's run_one: a run whose summary exists with the same command is
not run again, so an interrupted study resumes). Reported for each output
(crater depth, width and volume, peak force, energy loss, the brittle mode):

  - bands over the 2N points of A and B (each a draw of the inputs): mean,
    standard deviation, 5%, 50% and 95%; the probability of a brittle mode
    with its Wilson 95% interval;
  - Spearman rank correlations of every input with every output (A and B);
  - for --method sobol, first-order and total Sobol indices by Saltelli's
    estimator (OpenTURNS SaltelliSensitivityAlgorithm) with bootstrap 95%
    intervals, at N and at N/2 (the first half of the same sequence: the
    design's first N/2 points are those of a study of N/2), so that a
    reader sees whether doubling the sample moved an index by more than its
    interval.

The sample depends only on the table, N and the seed (not on --jobs: the
points are drawn before any run, and each run gives the same figures on any
thread count). --model ishigami evaluates the Ishigami function instead of
crater (closed-form indices: the estimator's check, tests/analysis/
uncertainty). Files in DIR: sample.csv (the design), results.csv (inputs and
outputs of every run), uncertainty.json (every figure), uncertainty.md (the
tables) and sensitivity.png (the rank correlations, and the Sobol indices
with their intervals where the sample resolves them).
doc/uncertainty.md has the study's commands and results.

Distributions (columns a, b):
  uniform a b            between a and b
  normal a b             mean a, standard deviation b
  log-uniform a b        log-uniform between a and b (a, b > 0)
  relative-uniform a b   the run's own value (from PRM, --set or crater's
                         default) times a factor uniform between a and b
  levels "v1 v2 ..."     one of the listed values, each equally likely (for
                         example two spacings; a is the list, b empty)
"""

import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

# Outputs: (name, summary key or rule, unit scale, unit).
OUTPUTS = [("depth", "crater_depth_m", 1e6, "um"),
           ("width", "crater_width_m", 1e6, "um"),
           ("volume", "crater_volume_m3", 1e18, "um^3"),
           ("peak_force", "max_contact_force_N", 1e3, "mN"),
           ("energy_loss", "energy_loss_fraction", 100.0, "%"),
           ("brittle", "removal_mode", 1.0, "0/1")]
ISHIGAMI = (7.0, 0.1)  # a, b
DISTRIBUTIONS = ("uniform", "normal", "log-uniform", "relative-uniform", "levels")


class Input:
    def __init__(self, row, line):
        where = "line %d" % line
        if None in row or any(row.get(k) is None for k in ("entry", "distribution", "a")):
            sys.exit("uncertainty: table %s: a row needs the five columns entry, "
                     "distribution, a, b, source (quote a source that holds a comma)"
                     % where)
        self.entry = row["entry"].strip()
        self.distribution = row["distribution"].strip()
        self.a, self.b = row["a"].strip(), (row.get("b") or "").strip()
        self.source = (row.get("source") or "").strip()
        self.base = None
        where = "line %d (%s)" % (line, self.entry)
        if not self.entry:
            sys.exit("uncertainty: table %s: the entry is empty" % where)
        if self.distribution not in DISTRIBUTIONS:
            sys.exit("uncertainty: table %s: distribution '%s' is none of %s"
                     % (where, self.distribution, ", ".join(DISTRIBUTIONS)))
        if self.distribution == "levels":
            self.levels = self.a.split()
            if len(self.levels) < 2 or len(set(self.levels)) != len(self.levels):
                sys.exit("uncertainty: table %s: levels needs two different values or "
                         "more in column a" % where)
            numeric = [is_number(v) for v in self.levels]
            if any(numeric) and not all(numeric):
                sys.exit("uncertainty: table %s: levels must be all numbers or all "
                         "words, not '%s'" % (where, self.a))
            return
        try:
            self.lo, self.hi = float(self.a), float(self.b)
            if not (math.isfinite(self.lo) and math.isfinite(self.hi)):
                raise ValueError
        except ValueError:
            sys.exit("uncertainty: table %s: columns a and b must be numbers, not "
                     "'%s', '%s'" % (where, self.a, self.b))
        if self.distribution == "normal":
            if not self.hi > 0:
                sys.exit("uncertainty: table %s: the standard deviation (b) must be "
                         "positive" % where)
        elif not self.hi > self.lo:
            sys.exit("uncertainty: table %s: b must exceed a" % where)
        if self.distribution == "log-uniform" and self.lo <= 0:
            sys.exit("uncertainty: table %s: log-uniform needs a > 0" % where)

    def value(self, u):
        """The input at the quantile u in [0, 1)."""
        d = self.distribution
        if d == "levels":
            return self.levels[min(int(u * len(self.levels)), len(self.levels) - 1)]
        if d == "uniform":
            x = self.lo + u * (self.hi - self.lo)
        elif d == "normal":
            from scipy.stats import norm
            x = self.lo + self.hi * norm.ppf(min(max(u, 1e-12), 1 - 1e-12))
        elif d == "log-uniform":
            x = math.exp(math.log(self.lo) + u * math.log(self.hi / self.lo))
        else:
            x = self.base * (self.lo + u * (self.hi - self.lo))
        return "%.6g" % x

    def number(self, text):
        """An input's value as a number (a level by its position)."""
        if self.distribution == "levels":
            try:
                return float(text)
            except ValueError:
                return float(self.levels.index(text))
        return float(text)


def is_number(text):
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


def read_table(path):
    if not os.path.exists(path):
        sys.exit("uncertainty: table %s not found" % path)
    with open(path, encoding="utf-8-sig") as f:
        numbered = [(k + 1, l) for k, l in enumerate(f)
                    if l.strip() and not l.lstrip().startswith("#")]
    reader = csv.reader([l for _, l in numbered], skipinitialspace=True)
    rows = list(reader)
    header = [h.strip() for h in rows[0]] if rows else []
    if header != ["entry", "distribution", "a", "b", "source"]:
        sys.exit("uncertainty: table %s: the first row that is no comment must be "
                 "entry,distribution,a,b,source (it is '%s')"
                 % (path, ",".join(header)))
    inputs = []
    for (line, _), cells in zip(numbered[1:], rows[1:]):
        if len(cells) != 5:
            sys.exit("uncertainty: table %s line %d: %d columns, not 5 (quote a source "
                     "that holds a comma)" % (path, line, len(cells)))
        inputs.append(Input(dict(zip(header, cells)), line))
    if not inputs:
        sys.exit("uncertainty: table %s has no inputs" % path)
    names = [i.entry for i in inputs]
    if len(set(names)) != len(names):
        sys.exit("uncertainty: table %s names an entry twice" % path)
    return inputs


def read_prm_values(path):
    """Entries set in a parameter file, by their full path Sub/Sub/Entry."""
    values, stack, text = {}, [], open(path).read()
    # deal.II joins a line ending in a backslash with the next.
    text = re.sub(r"\\[ \t]*\n", " ", text)
    for k, raw in enumerate(text.split("\n")):
        line = raw.split("#", 1)[0].strip()
        m = re.match(r"subsection\s+(.*)$", line)
        if m:
            stack.append(m.group(1).strip())
        elif line == "end":
            if not stack:
                sys.exit("uncertainty: %s: an 'end' without its subsection (line %d)"
                         % (path, k + 1))
            stack.pop()
        elif re.match(r"include\s", line):
            sys.exit("uncertainty: %s includes another file (line %d): relative inputs "
                     "need their values in one file; give them with --set"
                     % (path, k + 1))
        else:
            m = re.match(r"set\s+([^=]+?)\s*=\s*(.*)$", line)
            if m:
                values["/".join(stack + [m.group(1)])] = m.group(2).strip()
    return values


def base_values(args, inputs):
    """The run's own value of each relative input: --set, then PRM, then
    crater's default (crater --print-parameters prm)."""
    wanted = [i for i in inputs if i.distribution == "relative-uniform"]
    if not wanted:
        return
    given = dict(s.split("=", 1) for s in args.set)
    given = {k.strip(): v.strip() for k, v in given.items()}
    in_file = read_prm_values(args.prm)
    defaults = None
    for i in wanted:
        text = given.get(i.entry, in_file.get(i.entry))
        if text is None:
            if defaults is None:
                run = subprocess.run([args.crater, "--print-parameters", "prm"],
                                     capture_output=True, text=True)
                if run.returncode != 0:
                    sys.exit("uncertainty: %s --print-parameters prm failed: %s"
                             % (args.crater, run.stderr.strip()[:300]))
                out = run.stdout
                tmp = os.path.join(args.out, "defaults.prm")
                open(tmp, "w").write(out)
                defaults = read_prm_values(tmp)
            text = defaults.get(i.entry)
        if text is None:
            sys.exit("uncertainty: %s is no entry of crater's (relative-uniform needs "
                     "its value)" % i.entry)
        try:
            i.base = float(text)
        except ValueError:
            sys.exit("uncertainty: %s = '%s' is not a number (relative-uniform)"
                     % (i.entry, text))


def design(inputs, n, seed, method):
    """Saltelli's design: [(name, [value per input])], A and B first."""
    from scipy.stats import qmc
    d = len(inputs)
    u = qmc.Sobol(2 * d, scramble=True, seed=seed).random(n)
    A = [[inp.value(x) for inp, x in zip(inputs, row[:d])] for row in u]
    B = [[inp.value(x) for inp, x in zip(inputs, row[d:])] for row in u]
    points = [("A_%04d" % k, A[k]) for k in range(n)]
    points += [("B_%04d" % k, B[k]) for k in range(n)]
    if method == "sobol":
        for i in range(d):
            for k in range(n):
                row = list(A[k])
                row[i] = B[k][i]
                points.append(("AB%02d_%04d" % (i + 1, k), row))
    return points


def ishigami(x):
    a, b = ISHIGAMI
    return math.sin(x[0]) + a * math.sin(x[1]) ** 2 + b * x[2] ** 4 * math.sin(x[0])


def run_points(args, inputs, points):
    """Every point's outputs, {name: {output: value or None}}."""
    if args.model == "ishigami":
        def one(point):
            name, values = point
            return name, {"y": ishigami([float(v) for v in values])}
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            return dict(pool.map(one, points))
    from sweep import run_one
    runs = os.path.join(args.out, "runs")
    os.makedirs(runs, exist_ok=True)
    threads = max(1, (os.cpu_count() or 1) // args.jobs)
    common = list(args.set) + ["Run/Progress interval=0"]
    start, done, lock = time.time(), [0], threading.Lock()
    bad = []

    def one(point):
        name, values = point
        sets = common + ["%s=%s" % (i.entry, v) for i, v in zip(inputs, values)]
        _, _, wall = run_one(args.prm, runs, sets, threads, args.crater, name,
                             say=lambda m: None)
        with lock:
            done[0] += 1
            count = done[0]
        elapsed = time.time() - start
        eta = elapsed / count * (len(points) - count)
        if count % max(1, len(points) // 50) == 0 or count == len(points):
            print("uncertainty: %d of %d runs, %.0f s, about %.0f s to go"
                  % (count, len(points), elapsed, eta), flush=True)
        if wall < 0:
            bad.append(name)
            return name, None
        s = json.load(open(os.path.join(runs, name, "summary.json")))
        out = {}
        for key, field, scale, _ in OUTPUTS:
            if field == "removal_mode":
                out[key] = None if field not in s else float(s[field] == "brittle")
            else:
                v = s.get(field)
                out[key] = None if v is None else scale * float(v)
        return name, out

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = dict(pool.map(one, points))
    if bad:
        print("uncertainty: %d run(s) failed (%s...): their points are left out of "
              "the bands; the Sobol indices need every run" % (len(bad), bad[0]))
    return results


def quantile(values, q):
    v = sorted(values)
    t = q * (len(v) - 1)
    k = int(math.floor(t))
    return v[k] if k + 1 >= len(v) else v[k] + (t - k) * (v[k + 1] - v[k])


def wilson(k, n, z=1.959964):
    if n == 0:
        return None, None
    p = k / n
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, c - h), min(1.0, c + h)


def is_draw(name):
    """A point of sample A or B (an independent draw of the inputs)."""
    return name.startswith("A_") or name.startswith("B_")


def draw_values(points, results, key, keep=lambda values: True):
    """The output key of every draw whose run gave it (and keep(values))."""
    return [results[n][key] for n, v in points
            if is_draw(n) and keep(v) and results.get(n) and results[n].get(key) is not None]


def brittle_probability(values):
    """Share of brittle (1) values and Wilson's 95% interval."""
    k = sum(1 for v in values if v > 0.5)
    return {"probability": k / len(values),
            "probability_interval": list(wilson(k, len(values)))}


def bands(values):
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return {"n": n, "mean": mean, "sd": sd, "p05": quantile(values, 0.05),
            "p50": quantile(values, 0.5), "p95": quantile(values, 0.95),
            "min": min(values), "max": max(values)}


def rank_correlations(inputs, points, results, key):
    from scipy.stats import spearmanr
    xs = [[] for _ in inputs]
    ys = []
    for name, values in points:
        if not is_draw(name):
            continue
        r = results.get(name)
        if r is None or r.get(key) is None:
            continue
        ys.append(r[key])
        for j, (inp, v) in enumerate(zip(inputs, values)):
            xs[j].append(inp.number(v))
    out = {}
    for inp, x in zip(inputs, xs):
        if len(set(ys)) < 2 or len(set(x)) < 2:
            out[inp.entry] = None
        else:
            out[inp.entry] = float(spearmanr(x, ys).statistic)
    return out


# A 0/1 output (the mode) needs this many points of each kind in A and in B
# before its indices mean anything (with one brittle point in 16 the
# bootstrap intervals reach 1e30).
MIN_CLASS_POINTS = 4


def sobol(inputs, points, results, key, n, seed, bootstrap):
    """Saltelli's first-order and total indices with bootstrap 95% intervals
    from the first n points of A, B and each A_B^i; or a string saying why
    there are none (a run missing, no variance, too few of a 0/1 kind)."""
    import openturns as ot
    d = len(inputs)
    by_name = dict(points)
    order = ["A_%04d" % k for k in range(n)] + ["B_%04d" % k for k in range(n)]
    for i in range(d):
        order += ["AB%02d_%04d" % (i + 1, k) for k in range(n)]
    ys = []
    for name in order:
        r = results.get(name)
        if r is None or r.get(key) is None:
            return "run %s failed or lacks this output" % name
        ys.append([r[key]])
    for block, part in (("A", ys[:n]), ("B", ys[n:2 * n])):
        values = [y[0] for y in part]
        if len(set(values)) < 2:
            return "no variance in sample %s (every point %g)" % (block, values[0])
        if key == "brittle" and min(values.count(0.0), values.count(1.0)) < MIN_CLASS_POINTS:
            return ("sample %s has %d brittle of %d points: fewer than %d of a kind"
                    % (block, values.count(1.0), n, MIN_CLASS_POINTS))
    xs = [[inp.number(v) for inp, v in zip(inputs, by_name[name])] for name in order]
    ot.RandomGenerator.SetSeed(seed)
    ot.ResourceMap.SetAsUnsignedInteger("SobolIndicesAlgorithm-DefaultBootstrapSize",
                                        bootstrap)
    try:
        alg = ot.SaltelliSensitivityAlgorithm(ot.Sample(xs), ot.Sample(ys), n)
        s1, st = alg.getFirstOrderIndices(), alg.getTotalOrderIndices()
        i1, it = alg.getFirstOrderIndicesInterval(), alg.getTotalOrderIndicesInterval()
    except Exception as e:  # OpenTURNS raises on a degenerate sample
        return "OpenTURNS: %s" % str(e).splitlines()[0][:200]
    out = {}
    for j, inp in enumerate(inputs):
        out[inp.entry] = {
            "first": float(s1[j]),
            "first_interval": [float(i1.getLowerBound()[j]), float(i1.getUpperBound()[j])],
            "total": float(st[j]),
            "total_interval": [float(it.getLowerBound()[j]), float(it.getUpperBound()[j])]}
    wild = [e for e, v in out.items()
            if not all(math.isfinite(x) and -2 <= x <= 3
                       for x in v["first_interval"] + v["total_interval"])]
    if wild:
        return "intervals not finite or far outside [0, 1] (%s): the sample is too small" \
            % ", ".join(wild)
    return out


def marginal(inp):
    """The input's distribution in OpenTURNS (for the chaos basis)."""
    import openturns as ot
    d = inp.distribution
    if d == "levels":
        values = [[inp.number(v)] for v in inp.levels]
        return ot.UserDefined(ot.Sample(values), [1.0 / len(values)] * len(values))
    if d == "uniform":
        return ot.Uniform(inp.lo, inp.hi)
    if d == "relative-uniform":
        return ot.Uniform(inp.base * inp.lo, inp.base * inp.hi)
    if d == "normal":
        return ot.Normal(inp.lo, inp.hi)
    return ot.LogUniform(math.log(inp.lo), math.log(inp.hi))


def chaos(inputs, points, results, key, degree, seed, bootstrap):
    """Sobol indices of a polynomial chaos (OpenTURNS, Legendre/Hermite/...
    basis of total degree `degree`, sparse by LARS with corrected leave-one-
    out) fitted to every point of the design; Q2 by 5-fold cross-validation;
    bootstrap 95% intervals from refits on resampled points. A string says
    why there are none."""
    import openturns as ot
    # One thread: OpenTURNS's parallel sums would change the last digits of
    # the fit from one call to the next.
    ot.TBB.SetThreadsNumber(1)
    xs, ys = [], []
    for name, values in points:
        r = results.get(name)
        if r is None or r.get(key) is None:
            continue
        xs.append([inp.number(v) for inp, v in zip(inputs, values)])
        ys.append(r[key])
    if len(set(ys)) < 2:
        return "no variance"
    margins = [marginal(i) for i in inputs]
    dist = ot.ComposedDistribution(margins)
    # Total degree; a levels input has only len(levels) - 1 polynomials.
    enum = ot.HyperbolicAnisotropicEnumerateFunction(len(inputs), 1.0)
    enum.setUpperBound([len(i.levels) - 1 if i.distribution == "levels" else degree
                        for i in inputs])
    basis = ot.OrthogonalProductPolynomialFactory(
        [ot.StandardDistributionPolynomialFactory(m) for m in margins], enum)
    size = basis.getEnumerateFunction().getStrataCumulatedCardinal(degree)

    def fit(x, y):
        algo = ot.FunctionalChaosAlgorithm(
            ot.Sample(x), ot.Sample([[v] for v in y]), dist, ot.FixedStrategy(basis, size),
            ot.LeastSquaresStrategy(ot.LeastSquaresMetaModelSelectionFactory(
                ot.LARS(), ot.CorrectedLeaveOneOut())))
        algo.run()
        return algo.getResult()

    def indices(result):
        sob = ot.FunctionalChaosSobolIndices(result)
        return ([sob.getSobolIndex(j) for j in range(len(inputs))],
                [sob.getSobolTotalIndex(j) for j in range(len(inputs))])

    import random
    rng = random.Random(seed)
    n = len(ys)
    try:
        s1, st = indices(fit(xs, ys))
        # 5-fold cross-validation: Q2 = 1 - sum (y - y_cv)^2 / sum (y - mean)^2.
        order = list(range(n))
        rng.shuffle(order)
        folds = [order[k::5] for k in range(5)]
        press = 0.0
        for fold in folds:
            held = set(fold)
            model = fit([xs[i] for i in range(n) if i not in held],
                        [ys[i] for i in range(n) if i not in held]).getMetaModel()
            press += sum((ys[i] - model(xs[i])[0]) ** 2 for i in fold)
        mean = sum(ys) / n
        q2 = 1 - press / sum((y - mean) ** 2 for y in ys)
        boot1, boott = [], []
        for _ in range(bootstrap):
            pick = [rng.randrange(n) for _ in range(n)]
            b1, bt = indices(fit([xs[i] for i in pick], [ys[i] for i in pick]))
            boot1.append(b1)
            boott.append(bt)
    except Exception as e:  # OpenTURNS raises on a degenerate sample
        return "OpenTURNS: %s" % str(e).splitlines()[0][:200]

    def interval(samples, j):
        if not samples:
            return None
        v = sorted(b[j] for b in samples)
        return [quantile(v, 0.025), quantile(v, 0.975)]

    out = {"degree": degree, "points": n, "q2": q2, "indices": {}}
    for j, inp in enumerate(inputs):
        out["indices"][inp.entry] = {"first": s1[j], "first_interval": interval(boot1, j),
                                     "total": st[j], "total_interval": interval(boott, j)}
    return out


def ranking(indices, top=3):
    """The inputs with the largest total indices, largest first."""
    return sorted(indices, key=lambda e: -indices[e]["total"])[:top]


def convergence(half, full):
    """Largest change of a first-order index from N/2 to N against the
    half-width of its interval at N."""
    worst = None
    for entry, f in full.items():
        h = half[entry]
        change = abs(f["first"] - h["first"])
        width = 0.5 * (f["first_interval"][1] - f["first_interval"][0])
        r = {"entry": entry, "change": change, "half_width": width,
             "within": change <= width}
        if worst is None or change - width > worst["change"] - worst["half_width"]:
            worst = r
    return worst


def analyse(args, inputs, points, results):
    keys = ["y"] if args.model == "ishigami" else [o[0] for o in OUTPUTS]
    report = {"table": os.path.relpath(os.path.abspath(args.table), ROOT),
              "prm": None if args.model else os.path.relpath(os.path.abspath(args.prm), ROOT),
              "set": args.set, "model": args.model or "crater", "method": args.method,
              "samples": args.samples, "seed": args.seed, "runs": len(points),
              "failed": sum(1 for r in results.values() if r is None),
              "inputs": [{"entry": i.entry, "distribution": i.distribution, "a": i.a,
                          "b": i.b, "base": i.base, "source": i.source} for i in inputs],
              "outputs": {}}
    for key in keys:
        vals = draw_values(points, results, key)
        o = {"bands": bands(vals) if vals else None,
             "rank_correlation": rank_correlations(inputs, points, results, key)}
        if key == "brittle" and vals:
            o.update(brittle_probability(vals))
        # A levels input (a spacing, say) splits the bands: each level's own,
        # so that the numerical part can be read apart from the physical.
        for j, inp in enumerate(inputs):
            if inp.distribution != "levels":
                continue
            split = {}
            for level in inp.levels:
                part = draw_values(points, results, key,
                                   lambda v, j=j, level=level: v[j] == level)
                split[level] = bands(part) if part else None
                if key == "brittle" and part:
                    split[level].update(brittle_probability(part))
            o.setdefault("by_level", {})[inp.entry] = split
        if args.method == "sobol":
            for name, size in (("sobol", args.samples), ("sobol_half", args.samples // 2)):
                if size < 4:
                    continue
                r = sobol(inputs, points, results, key, size, args.seed, args.bootstrap)
                o[name] = r if isinstance(r, dict) else None
                if isinstance(r, str):
                    o[name + "_missing"] = r
            if o.get("sobol") and o.get("sobol_half"):
                o["convergence"] = convergence(o["sobol_half"], o["sobol"])
        if args.chaos_degree > 0 and key != "brittle":
            r = chaos(inputs, points, results, key, args.chaos_degree, args.seed,
                      args.chaos_bootstrap)
            o["chaos"] = r if isinstance(r, dict) else None
            if isinstance(r, str):
                o["chaos_missing"] = r
            # The same chaos on the design of N/2 (its points are the first
            # half of every block): how far the indices move when doubled.
            half = [(n, v) for n, v in points if int(n.rsplit("_", 1)[1]) < args.samples // 2]
            if o["chaos"] and args.samples >= 8:
                h = chaos(inputs, half, results, key, args.chaos_degree, args.seed,
                          args.chaos_bootstrap)
                if isinstance(h, dict) and args.chaos_bootstrap > 0:
                    o["chaos_half_q2"] = h["q2"]
                    o["chaos_convergence"] = convergence(h["indices"], o["chaos"]["indices"])
                    o["chaos_half_ranking"] = ranking(h["indices"])
        report["outputs"][key] = o
    return report


def write_tables(args, inputs, points, results, report):
    with open(os.path.join(args.out, "sample.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["point"] + [i.entry for i in inputs])
        for name, values in points:
            w.writerow([name] + values)
    keys = list(report["outputs"])
    with open(os.path.join(args.out, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["point"] + [i.entry for i in inputs] + keys)
        for name, values in points:
            r = results.get(name) or {}
            w.writerow([name] + values + ["" if r.get(k) is None else "%.6g" % r[k]
                                          for k in keys])
    json.dump(report, open(os.path.join(args.out, "uncertainty.json"), "w"), indent=1)
    write_markdown(args, inputs, points, report)


def markdown_output(key, o, inputs):
    """The lines of uncertainty.md for one output: what the indices rest on,
    then a row per input (rank correlation, Saltelli's, the chaos's)."""
    md = ["", "## %s" % key, ""]
    s = o.get("sobol")
    c = o.get("chaos")
    if o.get("sobol_missing"):
        md += ["No Saltelli indices: %s." % o["sobol_missing"], ""]
    if c:
        md += ["Chaos of degree %d on %d points: Q2 = %.2f (5-fold)."
               % (c["degree"], c["points"], c["q2"]), ""]
        cc = o.get("chaos_convergence")
        if cc:
            md[-2] += (" On the design of N/2 (Q2 %.2f) its first-order index of %s "
                       "moved most against its interval: %.3f (half-width %.3f): %s."
                       % (o["chaos_half_q2"], cc["entry"], cc["change"],
                          cc["half_width"], "within" if cc["within"] else "NOT within"))
            full_top = ranking(c["indices"])
            md[-2] += (" The three largest total indices: %s (at N/2: %s)."
                       % (", ".join(e.split("/")[-1] for e in full_top),
                          "the same" if full_top == o["chaos_half_ranking"] else
                          ", ".join(e.split("/")[-1] for e in o["chaos_half_ranking"])))
    elif o.get("chaos_missing"):
        md += ["No chaos indices: %s." % o["chaos_missing"], ""]
    md += ["| input | rank correlation | Saltelli S1 (95%) | ST (95%) "
           "| chaos S1 (95%) | ST (95%) |", "|---|---|---|---|---|---|"]

    def cell(e, kind):
        iv = e[kind + "_interval"]
        return "%.2f" % e[kind] + ("" if iv is None else " (%.2f, %.2f)" % tuple(iv))
    for inp in inputs:
        rc = o["rank_correlation"].get(inp.entry)
        row = "| %s | %s |" % (inp.entry, "-" if rc is None else "%+.2f" % rc)
        for source in (s, c and c["indices"]):
            if source:
                e = source[inp.entry]
                row += " %s | %s |" % (cell(e, "first"), cell(e, "total"))
            else:
                row += " - | - |"
        md.append(row)
    if o.get("convergence"):
        c = o["convergence"]
        md += ["", "From N/2 to N the first-order index of %s moved most against "
               "its interval: %.3f (half-width %.3f): %s." % (
                   c["entry"], c["change"], c["half_width"],
                   "within" if c["within"] else "NOT within")]
    return md


def write_markdown(args, inputs, points, report):
    """uncertainty.md: the bands, the bands by level, and per output the
    rank correlations and the indices."""
    units = {o[0]: o[3] for o in OUTPUTS}
    units["y"] = "-"
    md = ["# Uncertainty: %s" % (report["prm"] or "the Ishigami function"), "",
          "%s design, N = %d, seed %d, %d runs (%d failed); inputs from %s."
          % ("Saltelli" if args.method == "sobol" else "Bands (A and B)", args.samples,
             args.seed, len(points), report["failed"], report["table"]), "",
          "| output | mean | 5% | 50% | 95% | sd |", "|---|---|---|---|---|---|"]
    for key, o in report["outputs"].items():
        b = o["bands"]
        if b:
            md.append("| %s (%s) | %.4g | %.4g | %.4g | %.4g | %.3g |"
                      % (key, units[key], b["mean"], b["p05"], b["p50"], b["p95"], b["sd"]))
        if "probability" in o:
            lo, hi = o["probability_interval"]
            md[-1] += " P(brittle) %.2f (95%%: %.2f-%.2f)" % (o["probability"], lo, hi)
    for inp in inputs:
        if inp.distribution != "levels":
            continue
        md += ["", "By %s (each level's own points):" % inp.entry, "",
               "| output | " + " | ".join("%s: median [5-95%%] (n)" % l for l in inp.levels)
               + " |", "|---|" + "---|" * len(inp.levels)]
        for key, o in report["outputs"].items():
            cells = []
            for level in inp.levels:
                b = o.get("by_level", {}).get(inp.entry, {}).get(level)
                if not b:
                    cells.append("-")
                elif "probability" in b:
                    cells.append("P %.2f (%.2f-%.2f) (%d)" % (
                        b["probability"], *b["probability_interval"], b["n"]))
                else:
                    cells.append("%.4g [%.4g-%.4g] (%d)" % (b["p50"], b["p05"], b["p95"],
                                                           b["n"]))
            md.append("| %s (%s) | %s |" % (key, units[key], " | ".join(cells)))
    n_rank = 2 * args.samples
    md += ["", "Rank correlations over the %d points of A and B: one within +-%.2f "
           "(1.96 / sqrt(n - 1)) is not told apart from none at the 5%% level."
           % (n_rank, 1.96 / math.sqrt(max(1, n_rank - 1)))]
    for key, o in report["outputs"].items():
        md += markdown_output(key, o, inputs)
    open(os.path.join(args.out, "uncertainty.md"), "w").write("\n".join(md) + "\n")


def chart(args, inputs, report):
    """sensitivity.png: the rank correlations of every output (top) and,
    the Sobol indices with their intervals (bottom): the chaos's where it fits
    (5-fold Q2 of 0.8 or more), else Saltelli's where the sample resolves them."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = list(report["outputs"])

    def indices(o):
        """The chaos's indices where it fits (Q2 >= 0.8), else Saltelli's."""
        c = o.get("chaos")
        if c and c["q2"] >= 0.8:
            return c["indices"], "chaos, Q2 %.2f" % c["q2"]
        if o.get("sobol"):
            return o["sobol"], "Saltelli"
        return None, None
    with_sobol = [k for k in keys if indices(report["outputs"][k])[0]]
    rows = 2 if with_sobol else 1
    fig, axes = plt.subplots(rows, len(keys), figsize=(2.6 * len(keys) + 2, 3.6 * rows),
                             sharey=True, squeeze=False)
    labels = [i.entry.split("/")[-1] for i in inputs]
    y = list(range(len(inputs)))
    for col, key in enumerate(keys):
        o = report["outputs"][key]
        ax = axes[0][col]
        rc = [o["rank_correlation"].get(i.entry) for i in inputs]
        ax.barh(y, [0 if v is None else v for v in rc], color="tab:green", height=0.6)
        ax.set_xlim(-1, 1)
        ax.axvline(0, color="k", lw=0.5)
        ax.set_title("%s: rank correlation" % key, fontsize=9)
        if rows == 2:
            ax = axes[1][col]
            s, how = indices(o)
            if s:
                for off, kind, colour in ((-0.18, "first", "tab:blue"),
                                          (0.18, "total", "tab:orange")):
                    v = [s[i.entry][kind] for i in inputs]
                    iv = [s[i.entry][kind + "_interval"] or [v[j], v[j]]
                          for j, i in enumerate(inputs)]
                    lo = [max(0.0, v[j] - iv[j][0]) for j in range(len(inputs))]
                    hi = [max(0.0, iv[j][1] - v[j]) for j in range(len(inputs))]
                    ax.barh([t + off for t in y], v, height=0.34, color=colour,
                            xerr=[lo, hi], capsize=2,
                            label="first order" if kind == "first" else "total")
                ax.legend(fontsize=7, loc="lower right")
                ax.set_title("%s: Sobol (%s)" % (key, how), fontsize=8)
            else:
                ax.text(0.5, 0.5, "not resolved\nat N = %d" % args.samples,
                        ha="center", va="center", fontsize=8, transform=ax.transAxes)
                ax.set_title("%s: Sobol" % key, fontsize=9)
            ax.set_xlim(-0.5, 1.5)
            ax.axvline(0, color="k", lw=0.5)
    for row in axes:
        row[0].set_yticks(y)
        row[0].set_yticklabels(labels, fontsize=8)
        row[0].invert_yaxis()
    fig.suptitle("Sensitivity: %s, %s, N = %d (%d runs)"
                 % (report["prm"] or "Ishigami", os.path.basename(report["table"]),
                    args.samples, report["runs"]), fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "sensitivity.png"), dpi=100)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("prm", nargs="?", help="the parameter file (not with --model)")
    p.add_argument("--table", required=True, help="uncertain inputs (CSV)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--samples", type=int, default=32,
                   help="N, points of each base sample (a power of two)")
    p.add_argument("--method", choices=("sobol", "bands"), default="sobol",
                   help="sobol: N (d + 2) runs, bands and indices; bands: 2N runs")
    p.add_argument("--seed", type=int, default=1, help="of the sequence's scrambling")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                   help="runs side by side (default: one per core)")
    p.add_argument("--set", action="append", default=[],
                   help='override for every run, "Sub/Entry=value"')
    p.add_argument("--bootstrap", type=int, default=500,
                   help="bootstrap replicates of the indices' intervals")
    p.add_argument("--chaos-degree", type=int, default=2,
                   help="total degree of the polynomial chaos whose Sobol indices are "
                   "reported beside Saltelli's (0: none)")
    p.add_argument("--chaos-bootstrap", type=int, default=100,
                   help="refits on resampled points for the chaos indices' intervals")
    p.add_argument("--model", choices=("ishigami",), default=None,
                   help="a closed-form test function instead of crater")
    p.add_argument("--crater", default=os.path.join(ROOT, "build", "crater"))
    args = p.parse_args(argv)
    n = args.samples
    if n < 2 or n & (n - 1):
        sys.exit("uncertainty: --samples %d must be a power of two (2, 4, 8, ...): the "
                 "Sobol sequence is balanced only there" % n)
    if args.jobs < 1:
        sys.exit("uncertainty: --jobs must be 1 or more")
    for s in args.set:
        if "=" not in s or not s.split("=", 1)[0].strip():
            sys.exit('uncertainty: --set "%s" needs the form "Sub/Entry=value"' % s)
    if args.model is None:
        if not args.prm or not os.path.exists(args.prm):
            sys.exit("uncertainty: parameter file %s not found" % args.prm)
        if not os.path.exists(args.crater):
            sys.exit("uncertainty: %s not found: build first (scripts/setup)" % args.crater)
    inputs = read_table(args.table)
    fixed = {s.split("=", 1)[0].strip() for s in args.set}
    for i in inputs:
        if i.entry in fixed and i.distribution != "relative-uniform":
            sys.exit("uncertainty: --set %s fixes an entry the table draws: drop one of "
                     "them" % i.entry)
    if args.model == "ishigami" and len(inputs) != 3:
        sys.exit("uncertainty: the Ishigami function takes three inputs, the table "
                 "has %d" % len(inputs))
    os.makedirs(args.out, exist_ok=True)
    base_values(args, inputs)
    points = design(inputs, n, args.seed, args.method)
    print("uncertainty: %d inputs, N = %d, %d runs (%s), %d side by side"
          % (len(inputs), n, len(points), args.method, args.jobs), flush=True)
    results = run_points(args, inputs, points)
    report = analyse(args, inputs, points, results)
    write_tables(args, inputs, points, results, report)
    chart(args, inputs, report)
    print("uncertainty: %s/uncertainty.md, uncertainty.json, results.csv, sensitivity.png"
          % args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
