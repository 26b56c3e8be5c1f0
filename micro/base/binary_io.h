#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace hottear::micro
{
  /** A binary file that cannot be read: truncated, corrupt or of another format. */
  class BinaryFormatError : public std::runtime_error
  {
  public:
    explicit BinaryFormatError(const std::string &message) : std::runtime_error(message) {}
  };

  /**
   * Little helper for versioned binary files (RVE checkpoints): values are
   * appended to a byte buffer in the machine's representation (the header
   * records it), then written at once with a header and a checksum by
   * write_binary_file(). Usable by macro/ as well (no dependency).
   */
  class BinaryWriter
  {
  public:
    template <typename T>
    void
    put(const T &value)
    {
      static_assert(std::is_trivially_copyable_v<T>, "put: plain values only");
      const auto *p = reinterpret_cast<const char *>(&value);
      bytes.append(p, sizeof(T));
    }

    /** A vector: its length (64 bits), then its elements. */
    template <typename T>
    void
    put_vector(const std::vector<T> &values)
    {
      static_assert(std::is_trivially_copyable_v<T>, "put_vector: plain values only");
      put<std::uint64_t>(values.size());
      bytes.append(reinterpret_cast<const char *>(values.data()), sizeof(T) * values.size());
    }

    void
    put_string(const std::string &s)
    {
      put<std::uint64_t>(s.size());
      bytes.append(s);
    }

    const std::string &
    data() const
    {
      return bytes;
    }

  private:
    std::string bytes;
  };

  /**
   * Reads what a BinaryWriter wrote, checking every read against the end of
   * the buffer; errors name @p what_file and the item being read.
   */
  class BinaryReader
  {
  public:
    BinaryReader(std::string bytes, std::string what_file)
        : bytes(std::move(bytes)), file(std::move(what_file))
    {}

    template <typename T>
    T
    get(const char *item)
    {
      static_assert(std::is_trivially_copyable_v<T>, "get: plain values only");
      T value;
      take(&value, sizeof(T), item);
      return value;
    }

    template <typename T>
    std::vector<T>
    get_vector(const char *item, const std::size_t expected_size)
    {
      const auto n = get<std::uint64_t>(item);
      if (n != expected_size)
        fail(std::string(item) + ": " + std::to_string(n) + " values, expected " +
             std::to_string(expected_size));
      std::vector<T> values(n);
      take(values.data(), sizeof(T) * n, item);
      return values;
    }

    /** A vector of any length up to @p max_size. */
    template <typename T>
    std::vector<T>
    get_vector_up_to(const char *item, const std::size_t max_size)
    {
      const auto n = get<std::uint64_t>(item);
      if (n > max_size)
        fail(std::string(item) + ": " + std::to_string(n) + " values, at most " +
             std::to_string(max_size) + " expected");
      std::vector<T> values(n);
      take(values.data(), sizeof(T) * n, item);
      return values;
    }

    std::string
    get_string(const char *item);

    /** Throws unless every byte was read (trailing bytes: a corrupt file). */
    void
    expect_end() const;

    [[noreturn]] void
    fail(const std::string &what) const;

  private:
    void
    take(void *into, std::size_t n, const char *item);

    std::string bytes;
    std::size_t position = 0;
    std::string file;
  };

  /** FNV-1a, 64 bits, of @p bytes. */
  std::uint64_t
  checksum64(const std::string &bytes);

  /**
   * Writes @p payload behind a header: the 8-byte @p magic, the format
   * @p version, the writer's @p program_version, the payload size and its
   * checksum (then the payload).
   */
  void
  write_binary_file(std::ostream &out,
                    const char (&magic)[9],
                    std::uint32_t version,
                    const std::string &program_version,
                    const std::string &payload);

  /**
   * Reads a file of write_binary_file() and returns its payload; throws
   * BinaryFormatError naming @p file_name and what is wrong: not this kind
   * of file (magic), another format version, truncated, checksum mismatch.
   */
  std::string
  read_binary_file(std::istream &in,
                   const char (&magic)[9],
                   std::uint32_t version,
                   const std::string &file_name);
} // namespace hottear::micro
