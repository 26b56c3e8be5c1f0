#include <micro/base/binary_io.h>

#include <cstring>
#include <istream>
#include <iterator>
#include <ostream>
#include <sstream>

namespace hottear::micro
{
  namespace
  {
    /** 1 on little-endian machines: files record it and refuse the other order. */
    std::uint8_t
    byte_order()
    {
      const std::uint16_t one = 1;
      std::uint8_t first;
      std::memcpy(&first, &one, 1);
      return first;
    }
  } // namespace

  std::string
  BinaryReader::get_string(const char *item)
  {
    const auto n = get<std::uint64_t>(item);
    if (n > bytes.size() - position)
      fail(std::string("truncated reading ") + item);
    std::string s = bytes.substr(position, n);
    position += n;
    return s;
  }

  void
  BinaryReader::expect_end() const
  {
    if (position != bytes.size())
      fail(std::to_string(bytes.size() - position) + " bytes left after the last item");
  }

  void
  BinaryReader::fail(const std::string &what) const
  {
    throw BinaryFormatError(file + ": " + what);
  }

  void
  BinaryReader::take(void *into, const std::size_t n, const char *item)
  {
    if (n > bytes.size() - position)
      fail(std::string("truncated reading ") + item + " at byte " + std::to_string(position));
    if (n > 0)
      std::memcpy(into, bytes.data() + position, n);
    position += n;
  }

  std::uint64_t
  checksum64(const std::string &bytes)
  {
    std::uint64_t h = 14695981039346656037ull;
    for (const unsigned char c : bytes)
    {
      h ^= c;
      h *= 1099511628211ull;
    }
    return h;
  }

  void
  write_binary_file(std::ostream &out,
                    const char (&magic)[9],
                    const std::uint32_t version,
                    const std::string &program_version,
                    const std::string &payload)
  {
    BinaryWriter header;
    for (unsigned k = 0; k < 8; ++k)
      header.put<char>(magic[k]);
    header.put<std::uint32_t>(version);
    header.put<std::uint8_t>(byte_order());
    header.put_string(program_version);
    header.put<std::uint64_t>(payload.size());
    header.put<std::uint64_t>(checksum64(payload));
    out.write(header.data().data(), static_cast<std::streamsize>(header.data().size()));
    out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    if (!out)
      throw BinaryFormatError("could not write the binary file");
  }

  std::string
  read_binary_file(std::istream &in,
                   const char (&magic)[9],
                   const std::uint32_t version,
                   const std::string &file_name)
  {
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    BinaryReader reader(all, file_name);
    if (all.size() < 8 || all.compare(0, 8, magic, 8) != 0)
      reader.fail(std::string("not a ") + std::string(magic, 8) + " file (wrong magic bytes)");
    for (unsigned k = 0; k < 8; ++k)
      reader.get<char>("the magic bytes");
    const auto file_version = reader.get<std::uint32_t>("the format version");
    if (file_version != version)
      reader.fail("format version " + std::to_string(file_version) + ", this hottear reads version " +
                  std::to_string(version) + " only");
    if (reader.get<std::uint8_t>("the byte order") != byte_order())
      reader.fail("written on a machine of the other byte order");
    const std::string writer = reader.get_string("the writer's hottear version");
    const auto size          = reader.get<std::uint64_t>("the payload size");
    const auto sum           = reader.get<std::uint64_t>("the checksum");
    const std::size_t header = 8 + 4 + 1 + 8 + writer.size() + 8 + 8;
    if (all.size() - header < size)
      reader.fail("truncated: the header announces " + std::to_string(size) +
                  " bytes of state, the file holds " + std::to_string(all.size() - header) +
                  " (written by hottear " + writer + ")");
    if (all.size() - header > size)
      reader.fail(std::to_string(all.size() - header - size) +
                  " bytes beyond the announced state (written by hottear " + writer + ")");
    std::string payload = all.substr(header);
    if (checksum64(payload) != sum)
      reader.fail("corrupt: the checksum of the state does not match its header (written by hottear " +
                  writer + ")");
    return payload;
  }
} // namespace hottear::micro
