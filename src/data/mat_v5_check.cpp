#include "mat_v5_check.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "legtune/core/error.hpp"

// MAT v5 layout (MathWorks, "MAT-File Format", R2023b, ch. 1): a 128-byte header ending in the
// endian mark "IM" ("MI" when the writer's byte order differs from ours), then data elements of
// an 8-byte tag {u32 type, u32 byte count} and their data padded to 8 bytes. A tag whose upper 16
// bits are non-zero is the small form {u16 type, u16 byte count, up to 4 data bytes}. A compressed
// element (miCOMPRESSED) holds a zlib stream of further elements and is not padded. An array
// (miMATRIX) holds: array flags (class in the low byte, complex bit 0x0800), dimensions, name,
// then for a numeric or char array its real (and imaginary) data, for a cell array one miMATRIX
// per element, for a struct the field-name length, the names and one miMATRIX per element and
// field (column-major).

namespace legtune::data {
namespace {

constexpr std::uint32_t kMiInt8 = 1;
constexpr std::uint32_t kMiInt32 = 5;
constexpr std::uint32_t kMiUint32 = 6;
constexpr std::uint32_t kMiMatrix = 14;
constexpr std::uint32_t kMiCompressed = 15;
constexpr std::uint32_t kMiUtf8 = 16;

constexpr std::uint32_t kClassCell = 1;
constexpr std::uint32_t kClassStruct = 2;
constexpr std::uint32_t kClassChar = 4;
constexpr std::uint32_t kClassFirstNumeric = 6;  // double ...
constexpr std::uint32_t kClassLastNumeric = 15;  // ... uint64
constexpr std::uint32_t kComplexFlag = 0x0800;

constexpr int kMaxDepth = 64;                  // Normalized.AB01.Walk.s0x8.i0.jointAngles.X is 7
constexpr std::uint64_t kMaxRank = 32;         // MATLAB allows any; Reznick arrays have 3
constexpr std::uint64_t kMaxNameBytes = 4096;  // MATLAB names have at most 63 characters
constexpr std::uint64_t kMaxFieldNameBytes = std::uint64_t{1} << 20;

/// Bytes of one value of a MAT data type; 0 for a type that is not a value type.
std::uint64_t value_bytes(std::uint32_t type) {
  switch (type) {
    case 1:
    case 2:
    case 16:
      return 1;  // int8, uint8, utf8
    case 3:
    case 4:
    case 17:
      return 2;  // int16, uint16, utf16
    case 5:
    case 6:
    case 7:
    case 18:
      return 4;  // int32, uint32, single, utf32
    case 9:
    case 12:
    case 13:
      return 8;  // double, int64, uint64
    default:
      return 0;
  }
}

std::uint64_t padded(std::uint64_t bytes) {
  return (bytes + 7) / 8 * 8;
}

/// A u32 in the file's byte order (`swap`: the writer's differs from little-endian).
std::uint32_t u32(const char* p, bool swap) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto byte = static_cast<std::uint32_t>(static_cast<unsigned char>(p[i]));
    v |= swap ? byte << (8 * (3 - i)) : byte << (8 * i);
  }
  return v;
}

/// The contents of one top-level element as a sequence of bytes.
class Reader {
 public:
  virtual ~Reader() = default;
  /// Up to n bytes into out; fewer only at the end of the element.
  virtual std::uint64_t read(char* out, std::uint64_t n) = 0;
  bool read_all(char* out, std::uint64_t n) { return read(out, n) == n; }
  bool skip(std::uint64_t n) {
    std::array<char, 8192> scratch;
    while (n > 0) {
      const std::uint64_t k = std::min<std::uint64_t>(n, scratch.size());
      if (!read_all(scratch.data(), k)) return false;
      n -= k;
    }
    return true;
  }
};

/// An uncompressed element, read from the file (its size was checked against the file's).
class FileReader : public Reader {
 public:
  explicit FileReader(std::ifstream& in) : in_(in) {}
  std::uint64_t read(char* out, std::uint64_t n) override {
    in_.read(out, static_cast<std::streamsize>(n));
    return static_cast<std::uint64_t>(in_.gcount());
  }

 private:
  std::ifstream& in_;
};

/// A compressed element, inflated as it is read; every inflated byte is charged to `budget`.
class InflateReader : public Reader {
 public:
  InflateReader(std::ifstream& in, std::uint64_t compressed_bytes, std::uint64_t& budget,
                std::string where)
      : in_(in), compressed_left_(compressed_bytes), budget_(budget), where_(std::move(where)) {
    if (inflateInit(&z_) != Z_OK) throw Error(where_ + ": zlib could not start inflating");
  }
  ~InflateReader() override { inflateEnd(&z_); }
  InflateReader(const InflateReader&) = delete;
  InflateReader& operator=(const InflateReader&) = delete;

  std::uint64_t read(char* out, std::uint64_t n) override {
    std::uint64_t done = 0;
    while (done < n && !ended_) {
      if (z_.avail_in == 0 && compressed_left_ > 0) refill();
      const auto chunk = static_cast<uInt>(std::min<std::uint64_t>(n - done, 1u << 30));
      z_.next_out = reinterpret_cast<Bytef*>(out + done);
      z_.avail_out = chunk;
      const int rc = inflate(&z_, Z_NO_FLUSH);
      const std::uint64_t produced = chunk - z_.avail_out;
      done += produced;
      if (produced > budget_) {
        throw Error(where_ + ": inflates to more than the loader's limit of the bytes it reads");
      }
      budget_ -= produced;
      if (rc == Z_STREAM_END) {
        ended_ = true;
      } else if (rc == Z_BUF_ERROR && z_.avail_in == 0 && compressed_left_ == 0) {
        ended_ = true;  // the compressed bytes stop mid-stream: the caller sees a short read
      } else if (rc != Z_OK) {
        throw Error(where_ + ": compressed data is corrupt (zlib: " +
                    (z_.msg != nullptr ? z_.msg : "error " + std::to_string(rc)) + ")");
      }
    }
    return done;
  }

 private:
  void refill() {
    const std::uint64_t k = std::min<std::uint64_t>(compressed_left_, input_.size());
    in_.read(input_.data(), static_cast<std::streamsize>(k));
    if (static_cast<std::uint64_t>(in_.gcount()) != k) {
      throw Error(where_ + ": file: truncated inside compressed data");
    }
    compressed_left_ -= k;
    z_.next_in = reinterpret_cast<Bytef*>(input_.data());
    z_.avail_in = static_cast<uInt>(k);
  }

  std::ifstream& in_;
  std::uint64_t compressed_left_;
  std::uint64_t& budget_;
  std::string where_;
  z_stream z_{};
  std::array<char, 65536> input_{};
  bool ended_ = false;
};

struct Tag {
  std::uint32_t type = 0;
  std::uint64_t bytes = 0;
  std::uint64_t stored = 0;  ///< bytes the element occupies after its tag (padding included)
  std::array<char, 4> small{};
  bool is_small = false;
};

/// Walks arrays, keeping how many bytes are left in each enclosing element.
class Walker {
 public:
  Walker(Reader& r, std::string file, bool swap) : r_(r), file_(std::move(file)), swap_(swap) {}

  std::uint32_t u32(const char* p) const { return data::u32(p, swap_); }

  /// The tag of an element that must fit in `left` bytes (which it then takes from).
  Tag tag(std::uint64_t& left, const std::string& where) {
    std::array<char, 8> raw{};
    if (left < 8 || !r_.read_all(raw.data(), 8)) fail(where, "an element's tag is cut off");
    left -= 8;
    Tag t;
    const std::uint32_t first = u32(raw.data());
    if ((first >> 16) != 0) {
      t.is_small = true;
      t.type = first & 0xffff;
      t.bytes = first >> 16;
      std::copy(raw.begin() + 4, raw.end(), t.small.begin());
      if (t.bytes > 4)
        fail(where, "a small element declares " + std::to_string(t.bytes) + " bytes (at most 4)");
      return t;
    }
    t.type = first;
    t.bytes = u32(raw.data() + 4);
    if (t.bytes > left) {
      fail(where, "an element declares " + std::to_string(t.bytes) + " bytes, only " +
                      std::to_string(left) + " are left in the array that holds it");
    }
    t.stored = std::min(padded(t.bytes), left);
    left -= t.stored;
    return t;
  }

  /// The data of a (non-matrix) element, at most `max` bytes.
  std::string data(const Tag& t, std::uint64_t max, const std::string& where) {
    if (t.is_small) return std::string(t.small.data(), t.bytes);
    if (t.bytes > max) {
      fail(where, "an element of " + std::to_string(t.bytes) + " bytes where at most " +
                      std::to_string(max) + " are expected");
    }
    std::string s(t.stored, '\0');
    if (!r_.read_all(s.data(), t.stored)) fail(where, "the file ends inside an element");
    s.resize(t.bytes);
    return s;
  }

  void skip(const Tag& t, const std::string& where) {
    if (!t.is_small && !r_.skip(t.stored)) fail(where, "the file ends inside an element");
  }

  /// One array of `bytes` bytes (its tag already read).
  void matrix(std::uint64_t bytes, const std::string& where, int depth) {
    if (depth > kMaxDepth) fail(where, "arrays nested deeper than " + std::to_string(kMaxDepth));
    if (bytes == 0) return;  // an empty placeholder (an unset field or cell)
    std::uint64_t left = bytes;
    const Tag flags_tag = tag(left, where);
    if (flags_tag.type != kMiUint32 || flags_tag.bytes != 8)
      fail(where, "array flags are malformed");
    const std::string flags = data(flags_tag, 8, where);
    const std::uint32_t klass = u32(flags.data()) & 0xff;
    const bool complex = (u32(flags.data()) & kComplexFlag) != 0;

    const Tag dims_tag = tag(left, where);
    if (dims_tag.type != kMiInt32 || dims_tag.bytes % 4 != 0 || dims_tag.bytes < 8) {
      fail(where, "dimensions are malformed");
    }
    const std::string dims = data(dims_tag, 4 * kMaxRank, where);
    std::uint64_t count = 1;
    std::string shape;
    for (std::size_t i = 0; i < dims.size(); i += 4) {
      const auto d = static_cast<std::int32_t>(u32(dims.data() + i));
      if (d < 0) fail(where, "a negative dimension (" + std::to_string(d) + ")");
      shape += (i ? "x" : "") + std::to_string(d);
      // Saturate: a count past 2^40 is refused below anyway (no file holds that many bytes).
      count =
          std::min<std::uint64_t>(count * static_cast<std::uint64_t>(d), std::uint64_t{1} << 40);
    }
    const Tag name_tag = tag(left, where);
    if (name_tag.type != kMiInt8) fail(where, "the array name is malformed");
    const std::string name = data(name_tag, kMaxNameBytes, where);
    const std::string here = where.empty() ? name : where;
    const std::string declared = "a " + shape + " array";

    if (klass == kClassCell) {
      children(
          count, 1, left, declared + " of cells", here, depth,
          [&](std::uint64_t e, std::uint64_t) { return here + "{" + std::to_string(e + 1) + "}"; });
    } else if (klass == kClassStruct) {
      const Tag length_tag = tag(left, here);
      const std::string length_bytes = data(length_tag, 4, here);
      if (length_tag.type != kMiInt32 || length_bytes.size() != 4)
        fail(here, "the field-name length is malformed");
      const std::uint32_t length = u32(length_bytes.data());
      const Tag names_tag = tag(left, here);
      if (names_tag.type != kMiInt8 || (length == 0 && names_tag.bytes != 0) ||
          (length != 0 && names_tag.bytes % length != 0)) {
        fail(here, "the field names are malformed (name length " + std::to_string(length) + ", " +
                       std::to_string(names_tag.bytes) + " bytes of names)");
      }
      const std::string names = data(names_tag, kMaxFieldNameBytes, here);
      std::vector<std::string> fields;
      for (std::size_t i = 0; length != 0 && i < names.size(); i += length) {
        fields.emplace_back(names.c_str() + i, strnlen(names.c_str() + i, length));
      }
      children(count, fields.size(), left,
               declared + " of structs with " + std::to_string(fields.size()) + " fields", here,
               depth, [&](std::uint64_t e, std::uint64_t f) {
                 return here + (count > 1 ? "(" + std::to_string(e + 1) + ")" : "") + "." +
                        fields[f];
               });
    } else if (klass == kClassChar || (klass >= kClassFirstNumeric && klass <= kClassLastNumeric)) {
      if (count == 0 && left == 0) return;
      values(count, left, declared, here);
      if (complex) values(count, left, declared + " (imaginary part)", here);
    } else {
      fail(
          here,
          "an array of MATLAB class " + std::to_string(klass) +
              " (sparse, object, function handle or opaque), which a gait data file does not hold");
    }
    if (!r_.skip(left)) fail(here, "the file ends inside the array");
  }

 private:
  /// A numeric or char array's data: exactly `count` values (UTF-8: count to 4*count bytes).
  void values(std::uint64_t count, std::uint64_t& left, const std::string& declared,
              const std::string& here) {
    const Tag t = tag(left, here);
    const std::uint64_t size = value_bytes(t.type);
    if (size == 0)
      fail(here, "array data of MAT type " + std::to_string(t.type) + ", not a value type");
    const bool fits =
        t.type == kMiUtf8 ? t.bytes >= count && t.bytes <= 4 * count : t.bytes == count * size;
    if (!fits) {
      fail(here, declared + " declares " + std::to_string(count) + " values, its data holds " +
                     std::to_string(t.bytes) + " bytes of " + std::to_string(size) +
                     "-byte values");
    }
    skip(t, here);
  }

  /// count × fields arrays follow, each at least a tag: check that they can before walking them.
  template <class NameOf>
  void children(std::uint64_t count, std::uint64_t fields, std::uint64_t& left,
                const std::string& declared, const std::string& here, int depth, NameOf name_of) {
    if (fields != 0 && count > left / 8 / fields) {
      fail(here, declared + " declares " + std::to_string(count * fields) + " arrays, only " +
                     std::to_string(left) + " bytes follow (each array takes at least 8)");
    }
    for (std::uint64_t e = 0; e < count; ++e) {
      for (std::uint64_t f = 0; f < fields; ++f) {
        const std::string child = name_of(e, f);
        const Tag t = tag(left, child);
        if (t.type != kMiMatrix)
          fail(child, "expected an array (miMATRIX), got MAT type " + std::to_string(t.type));
        matrix(t.bytes, child, depth + 1);
        if (!r_.skip(t.stored - t.bytes)) fail(child, "the file ends inside the array");
      }
    }
  }

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw Error(file_ + ": " + (where.empty() ? "file" : where) + ": damaged MAT v5 file: " + what);
  }

  Reader& r_;
  std::string file_;
  bool swap_;
};

}  // namespace

void check_mat_header(const std::filesystem::path& path) {
  const std::string expected =
      path.string() + ": file: expected a MATLAB MAT file (v5 or v7.3/HDF5) with its 128-byte "
      "header (version 0x0100 or 0x0200, endian mark IM), got ";
  std::ifstream in(path, std::ios::binary);
  std::array<char, 128> header{};
  if (!in.read(header.data(), header.size())) {
    throw Error(expected + "a file of " + std::to_string(in.gcount()) + " bytes");
  }
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(header[i]); };
  const bool same_order = byte(126) == 'I' && byte(127) == 'M';
  const bool swapped = byte(126) == 'M' && byte(127) == 'I';
  const unsigned version = swapped ? (byte(124) << 8) | byte(125) : (byte(125) << 8) | byte(124);
  if ((same_order || swapped) && (version == 0x0100 || version == 0x0200)) return;
  char got[96];
  std::snprintf(got, sizeof got, "bytes 124-127 = %02x %02x %02x %02x", byte(124), byte(125),
                byte(126), byte(127));
  throw Error(expected + got + " (not a MAT file, or MAT v4, which legtune does not read)");
}

void check_mat_v5_structure(const std::filesystem::path& path, std::uint64_t max_bytes) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  const std::uint64_t file_size = std::filesystem::file_size(path);
  std::array<char, 128> header{};
  if (!in.read(header.data(), header.size())) {
    throw Error(file + ": file: truncated MAT v5 file (shorter than its 128-byte header)");
  }
  const bool swap = header[126] == 'M' && header[127] == 'I';
  std::uint64_t budget = max_bytes;
  std::uint64_t at = header.size();
  while (at < file_size) {
    std::array<char, 8> raw{};
    in.seekg(static_cast<std::streamoff>(at));
    if (file_size - at < 8 || !in.read(raw.data(), 8)) {
      throw Error(file + ": file: truncated MAT v5 file (cannot read 8 bytes at byte " +
                  std::to_string(at) + ")");
    }
    const std::uint32_t type = u32(raw.data(), swap);
    const std::uint64_t size = u32(raw.data() + 4, swap);
    if (at + 8 + size > file_size) {
      throw Error(file + ": file: truncated: a data element at byte " + std::to_string(at) +
                  " declares " + std::to_string(size) + " bytes, the file ends at byte " +
                  std::to_string(file_size));
    }
    const std::string where = file + ": file: the data element at byte " + std::to_string(at);
    // A MAT v5 file's variables are arrays, plain or compressed; anything else (a header followed
    // by zeros reads as type 0, size 0, eight bytes at a time) is refused at once, not walked.
    if (type != kMiCompressed && type != kMiMatrix) {
      throw Error(where + " has MAT type " + std::to_string(type) +
                  ": a MAT v5 file's variables are arrays (type 14) or compressed arrays (type 15)");
    }
    if (type == kMiCompressed) {
      InflateReader r(in, size, budget, where);
      Walker w(r, file, swap);
      std::array<char, 8> inner{};
      while (const std::uint64_t n = r.read(inner.data(), 8)) {
        if (n < 8) throw Error(where + ": compressed data ends inside an element's tag");
        const std::uint32_t inner_type = u32(inner.data(), swap);
        const std::uint64_t inner_size = u32(inner.data() + 4, swap);
        if (inner_type == kMiMatrix) {
          w.matrix(inner_size, "", 0);
        } else if (!r.skip(inner_size)) {
          throw Error(where + ": compressed data ends inside an element");
        }
      }
    } else if (type == kMiMatrix) {
      if (size > budget) throw Error(where + ": more bytes than the loader's limit");
      budget -= size;
      FileReader r(in);
      Walker w(r, file, swap);
      w.matrix(size, "", 0);
    }
    // Compressed elements are not padded; others pad to 8 bytes.
    at += 8 + (type == kMiCompressed ? size : padded(size));
  }
}

}  // namespace legtune::data
