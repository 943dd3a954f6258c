*KEYWORD
$ The paper's glass (Cao et al. 2021, Table 1) as an LS-DYNA card, SI units.
$ crater --import-keyword prm/verification/keyword/table1_si.k
*CONTROL_UNITS
$   LENGTH      TIME      MASS      TEMP
         m         s        kg         k
*MAT_JOHNSON_HOLMQUIST_CERAMICS_TITLE
K9 glass, Cao et al. 2021 Table 1
$#     MID        RO         G         A         B         C         M         N
         1      2530   3.04E10      0.93     0.088     0.003      0.35      0.77
$#    EPS0         T     SFMAX       HEL      PHEL      BETA
       1.0    1.50E8       0.5   5.95E09   2.92E09       1.0
$#      D1        D2        K1        K2        K3        FS
     0.053      0.85   4.54E10 -1.38E11   2.90E11      -1.0
*END
