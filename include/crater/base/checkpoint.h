#ifndef crater_base_checkpoint_h
#define crater_base_checkpoint_h

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace crater
{
  /**
   * A checkpoint: the whole state of a run as named one-dimensional HDF5
   * datasets ("particles/x", "driver/step", ...), so that a resumed run
   * continues bit-identically. Numbers are stored in their native binary
   * form (doubles exactly). Writing goes to FILE.part, which close() renames
   * onto FILE: a checkpoint is either complete or absent. Reading a missing
   * entry or one of another length throws InputError naming the file and
   * the entry (a checkpoint of another version or scene).
   */
  class Checkpoint
  {
  public:
    enum class Mode
    {
      write,
      read,
      /** No file: puts are dropped (the MPI ranks other than 0, which take
       * part in gathering the state that rank 0 writes). */
      discard
    };
    Checkpoint(const std::string &file, Mode mode);
    /** Without close(), a written FILE.part is removed. */
    ~Checkpoint();

    /** An array of @p n numbers; T: double, int, unsigned int or uint8_t
     * (instantiated in checkpoint.cc). */
    template <typename T>
    void
    put(const std::string &name, const T *data, std::size_t n);
    void
    put(const std::string &name, const std::string &text);
    void
    put(const std::string &name, double value)
    {
      put(name, &value, 1);
    }
    void
    put(const std::string &name, long long value);

    /** Entries of a read checkpoint: @p n must be the stored length. */
    template <typename T>
    void
    get(const std::string &name, T *data, std::size_t n) const;
    std::size_t
    length(const std::string &name) const;
    bool
    has(const std::string &name) const;
    std::string
    get_string(const std::string &name) const;
    double
    get_double(const std::string &name) const
    {
      double v = 0;
      get(name, &v, 1);
      return v;
    }
    long long
    get_integer(const std::string &name) const;

    /** Arrays of numbers or of fixed-size Eigen vectors and matrices. */
    template <typename T>
    void
    put(const std::string &name, const std::vector<T> &v)
    {
      put(name, scalars(v.data()), v.size() * components<T>());
    }
    template <typename T>
    void
    get(const std::string &name, std::vector<T> &v) const
    {
      v.resize(length(name) / components<T>());
      get(name, scalars(v.data()), v.size() * components<T>());
    }
    template <typename Derived>
    void
    put_eigen(const std::string &name, const Eigen::MatrixBase<Derived> &m)
    {
      const typename Derived::PlainObject plain = m;
      put(name, plain.data(), plain.size());
    }
    template <typename Derived>
    void
    get_eigen(const std::string &name, Eigen::MatrixBase<Derived> &m) const
    {
      typename Derived::PlainObject plain = m;
      get(name, plain.data(), plain.size());
      m = plain;
    }

    /** Flush and rename FILE.part onto FILE (write mode; OutputError). */
    void
    close();

    const std::string &
    file() const
    {
      return file_name;
    }

  private:
    template <typename T>
    static constexpr std::size_t
    components()
    {
      if constexpr (std::is_arithmetic_v<T>)
        return 1;
      else
        return T::SizeAtCompileTime;
    }
    /** The numbers of an array: fixed-size Eigen objects hold exactly
     * their coefficients, one after the other. */
    template <typename T>
    static auto
    scalars(T *p)
    {
      using U = std::remove_const_t<T>;
      static_assert(!std::is_same_v<U, bool>, "store bools as uint8_t");
      if constexpr (std::is_arithmetic_v<U>)
        return p;
      else
        {
          static_assert(sizeof(U)
                        == sizeof(typename U::Scalar) * U::SizeAtCompileTime);
          using S = std::conditional_t<std::is_const_v<T>,
                                       const typename U::Scalar,
                                       typename U::Scalar>;
          return reinterpret_cast<S *>(p);
        }
    }

    struct Impl;
    std::unique_ptr<Impl> impl;
    std::string           file_name;
    Mode                  mode;
  };
} // namespace crater

#endif
