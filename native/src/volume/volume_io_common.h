// Internal: pieces shared by the volume readers and writers (file bytes,
// sample decoding, ASCII number lists, header tokenising).
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "surfvol/volume.h"

namespace surfvol::detail {

// The whole file; ParseError "<path>: no such file" / "cannot read".
HugePageVector<unsigned char> read_file_bytes(const std::string& path);

// gzip (zlib) for NRRD's "encoding: gzip". gunzip: up to `wanted` bytes of
// the gzip or zlib stream that starts at data[offset], fewer if the stream
// ends first; corrupt data are a ParseError naming `path`. gzip_bytes: bytes
// as one gzip member, deflated at zlib's default level.
HugePageVector<unsigned char> gunzip(const HugePageVector<unsigned char>& data, std::size_t offset,
                                     std::size_t wanted, const std::string& path);
std::vector<unsigned char> gzip_bytes(const std::vector<unsigned char>& bytes, const std::string& path);

// Converts `count` samples of `type` stored in `order` at `bytes` to floats.
void decode_samples(const unsigned char* bytes, std::size_t count, VoxelType type, ByteOrder order, float* out);

// Parses `count` whitespace-separated numbers from bytes[begin, end) into
// out, resized to `count` only once the text is long enough to hold them
// (a character and a separator per number): a header that asks for more
// samples than the file can hold is a ParseError, not an allocation of
// memory the machine may not have. ParseError (prefixed with `where`) names
// the byte offset of a bad token, or says how many numbers were found when
// there are too few. Returns the offset just after the last number read.
std::size_t parse_ascii_samples(const HugePageVector<unsigned char>& bytes, std::size_t begin, std::size_t end,
                                std::size_t count, const std::string& where, HugePageVector<float>& out);

// Whitespace-separated tokens of a header line.
std::vector<std::string_view> split_words(std::string_view line);

// Trims spaces, tabs and a trailing '\r'.
std::string_view trim(std::string_view s);

std::string lowercase(std::string_view s);

// Strict number parsing of one token (the whole token must be the number).
bool parse_size(std::string_view token, std::size_t& out);
bool parse_long(std::string_view token, long long& out);
bool parse_double(std::string_view token, double& out);

}  // namespace surfvol::detail
