// Volume file formats: the shared NRRD volumes, round trips through every
// reader, and clear errors for bad headers and truncated files. OpenVDB
// files that surfvol does not write (sparse, double, rotated, vector grids)
// are made here with libopenvdb itself.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <string>

#include "surfvol/errors.h"
#include "surfvol/volume.h"

using namespace surfvol;
namespace fs = std::filesystem;

namespace {

const fs::path kVolumes = fs::path(SURFVOL_SHARED_DATA) / "volumes";

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("surfvol_volume_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// bytes as one gzip member (what teem and 3D Slicer write for "encoding: gzip").
std::string gzip(const std::string& bytes) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, uLong(bytes.size())) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = uInt(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// Where a NRRD's attached data starts: after the first empty line.
std::size_t nrrd_data_offset(const std::string& file) { return file.find("\n\n") + 2; }

// Pearson correlation of neighbouring samples along axis a: destroyed by a
// wrong byte order, offset or axis order.
double neighbour_correlation(const Volume& v, int a) {
  std::vector<double> x, y;
  for (std::size_t k = 0; k < v.dims[2]; ++k)
    for (std::size_t j = 0; j < v.dims[1]; ++j)
      for (std::size_t i = 0; i < v.dims[0]; ++i) {
        std::array<std::size_t, 3> q{i, j, k};
        if (++q[a] >= v.dims[a]) continue;
        x.push_back(v.at(i, j, k));
        y.push_back(v.at(q[0], q[1], q[2]));
      }
  const double n = double(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n, my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

Volume small_random_volume(std::size_t nx, std::size_t ny, std::size_t nz, unsigned seed) {
  Volume v;
  v.dims = {nx, ny, nz};
  v.spacing = {0.5, 1.25, 2.0};
  v.origin = {-1.0, 3.5, 0.25};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-100, 100);
  v.values.resize(v.num_samples());
  for (float& x : v.values) x = u(rng);
  return v;
}

template <class Fn>
std::string parse_error_message(Fn&& fn) {
  try {
    fn();
  } catch (const ParseError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "no exception";
}

}  // namespace

TEST(VolumeIO, SharedNrrdVolumes) {
  // Facts from ../shared/data/README.md: sizes, spacing, origin, value ranges and means.
  struct Expected {
    const char* file;
    std::size_t size;
    double min, max, mean, mean_tolerance;
  };
  for (const Expected& e : {Expected{"ironProt.nrrd", 68, 0, 255, 13.14, 0.005},
                            Expected{"neghip.nrrd", 66, 0, 255, 16.78, 0.005},
                            Expected{"hydrogen.nrrd", 64, 0, 1, 0.01852, 0.000005}}) {
    const fs::path path = kVolumes / e.file;
    ASSERT_TRUE(fs::exists(path)) << "test data missing: " << path << " (see ../shared/data/README.md)";
    const Volume v = read_volume(path.string());
    EXPECT_EQ(v.dims, (std::array<std::size_t, 3>{e.size, e.size, e.size})) << e.file;
    EXPECT_EQ(v.spacing, (Vec3{1, 1, 1})) << e.file;
    EXPECT_EQ(v.origin, (Vec3{0, 0, 0})) << e.file;
    ASSERT_EQ(v.values.size(), e.size * e.size * e.size);
    const auto [lo, hi] = std::minmax_element(v.values.begin(), v.values.end());
    EXPECT_EQ(*lo, e.min) << e.file;
    EXPECT_EQ(*hi, e.max) << e.file;
    const double mean = std::accumulate(v.values.begin(), v.values.end(), 0.0) / double(v.values.size());
    EXPECT_NEAR(mean, e.mean, e.mean_tolerance) << e.file;
    for (int a = 0; a < 3; ++a) EXPECT_GT(neighbour_correlation(v, a), 0.9) << e.file << " axis " << a;
  }
}

TEST(VolumeIO, NrrdRoundTrip) {
  TempDir tmp;
  const Volume v = small_random_volume(5, 4, 3, 1);
  write_nrrd(tmp.file("v.nrrd"), v);
  const Volume w = read_nrrd(tmp.file("v.nrrd"));
  EXPECT_EQ(w.dims, v.dims);
  EXPECT_EQ(w.spacing, v.spacing);
  EXPECT_EQ(w.origin, v.origin);
  EXPECT_EQ(w.values, v.values);
  // Compressed: the same volume back, in fewer bytes for smooth data.
  const Volume smooth = read_nrrd((kVolumes / "hydrogen.nrrd").string());
  write_nrrd(tmp.file("raw.nrrd"), smooth);
  write_nrrd(tmp.file("gz.nrrd"), smooth, true);
  EXPECT_LT(fs::file_size(tmp.file("gz.nrrd")), fs::file_size(tmp.file("raw.nrrd")) / 2);
  const std::string head = read_bytes(tmp.file("gz.nrrd"));
  EXPECT_NE(head.substr(0, nrrd_data_offset(head)).find("encoding: gzip\n"), std::string::npos);
  const Volume back = read_nrrd(tmp.file("gz.nrrd"));
  EXPECT_EQ(back.dims, smooth.dims);
  EXPECT_EQ(back.values, smooth.values);
  write_nrrd(tmp.file("small.nrrd"), v, true);
  EXPECT_EQ(read_nrrd(tmp.file("small.nrrd")).values, v.values);
}

TEST(VolumeIO, NrrdDetachedAsciiBigEndianAndSkips) {
  TempDir tmp;
  // Detached header, big-endian int16, one line and 3 bytes to skip.
  const int16_t samples[8] = {-300, 2, 3, 4, 5, 6, 7, 32000};
  std::string data = "junk line\nxyz";
  for (int16_t s : samples) {
    data.push_back(char(uint16_t(s) >> 8));
    data.push_back(char(uint16_t(s) & 0xff));
  }
  write_bytes(tmp.file("v.raw"), data);
  write_bytes(
      tmp.file("v.nhdr"),
      "NRRD0005\n# detached\ntype: short\ndimension: 3\nsizes: 2 2 2\nspacings: 0.5 nan 2\n"
      "endian: big\nencoding: raw\nline skip: 1\nbyte skip: 3\ndata file: v.raw\nkinds: domain domain domain\n");
  Volume v = read_volume(tmp.file("v.nhdr"));
  EXPECT_EQ(v.values, (detail::HugePageVector<float>{-300, 2, 3, 4, 5, 6, 7, 32000}));
  EXPECT_EQ(v.spacing, (Vec3{0.5, 1, 2}));
  // byte skip -1: the samples are the last bytes of the file.
  write_bytes(tmp.file("w.nhdr"),
              "NRRD0004\ntype: int16\ndimension: 3\nsizes: 2 2 2\nendian: big\nencoding: raw\nbyte skip: -1\n"
              "data file: v.raw\n");
  EXPECT_EQ(read_nrrd(tmp.file("w.nhdr")).values, v.values);
  // ASCII encoding, attached, space origin and key:=value lines.
  write_bytes(tmp.file("a.nrrd"),
              "NRRD0004\ntype: double\ndimension: 3\nsizes: 3 1 1\nencoding: ascii\nspace: right-anterior-superior\n"
              "space directions: (2,0,0) (0,3,0) (0,0,4)\nspace origin: (1, -2, 3.5)\nmodality:=CT\n\n1.5 -2\n1e3\n");
  v = read_nrrd(tmp.file("a.nrrd"));
  EXPECT_EQ(v.values, (detail::HugePageVector<float>{1.5f, -2.f, 1000.f}));
  EXPECT_EQ(v.spacing, (Vec3{2, 3, 4}));
  EXPECT_EQ(v.origin, (Vec3{1, -2, 3.5}));
}

TEST(VolumeIO, NrrdGzipAttachedDetachedAndErrors) {
  TempDir tmp;
  const std::string raw = read_bytes((kVolumes / "ironProt.nrrd").string());
  ASSERT_FALSE(raw.empty()) << "test data missing: " << kVolumes;
  const std::size_t at = nrrd_data_offset(raw);
  std::string header = raw.substr(0, at);
  const std::size_t encoding = header.find("encoding: raw");
  ASSERT_NE(encoding, std::string::npos);
  header.replace(encoding, 13, "encoding: gzip");
  const std::string packed = gzip(raw.substr(at));
  ASSERT_LT(packed.size(), raw.size() - at);
  write_bytes(tmp.file("iron.nrrd"), header + packed);
  const Volume expected = read_nrrd((kVolumes / "ironProt.nrrd").string()), v = read_volume(tmp.file("iron.nrrd"));
  EXPECT_EQ(v.dims, expected.dims);
  EXPECT_EQ(v.spacing, expected.spacing);
  EXPECT_EQ(v.values, expected.values);

  // Detached, big-endian int16: the line skip before the compressed stream, the byte skip after it.
  const int16_t samples[8] = {-300, 2, 3, 4, 5, 6, 7, 32000};
  std::string data = "xyz";
  for (int16_t x : samples) {
    data.push_back(char(uint16_t(x) >> 8));
    data.push_back(char(uint16_t(x) & 0xff));
  }
  write_bytes(tmp.file("v.raw.gz"), "a text line\n" + gzip(data));
  write_bytes(tmp.file("v.nhdr"), "NRRD0005\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: big\nencoding: gz\n"
                                  "line skip: 1\nbyte skip: 3\ndata file: v.raw.gz\n");
  EXPECT_EQ(read_volume(tmp.file("v.nhdr")).values,
            (detail::HugePageVector<float>{-300, 2, 3, 4, 5, 6, 7, 32000}));

  // A stream cut short, or corrupt, or with too few samples: errors that say so.
  write_bytes(tmp.file("cut.nrrd"), header + packed.substr(0, packed.size() / 2));
  std::string m = parse_error_message([&] { read_nrrd(tmp.file("cut.nrrd")); });
  EXPECT_NE(m.find("data truncated"), std::string::npos) << m;
  EXPECT_NE(m.find(std::to_string(68 * 68 * 68) + " bytes after decompression"), std::string::npos) << m;
  std::string corrupt = packed;
  for (std::size_t i = 100; i < 200; ++i) corrupt[i] = char(~corrupt[i]);
  write_bytes(tmp.file("corrupt.nrrd"), header + corrupt);
  m = parse_error_message([&] { read_nrrd(tmp.file("corrupt.nrrd")); });
  EXPECT_NE(m.find("gzip data are corrupt"), std::string::npos) << m;
  write_bytes(tmp.file("short.nrrd"), header + gzip(raw.substr(at, 1000)));
  m = parse_error_message([&] { read_nrrd(tmp.file("short.nrrd")); });
  EXPECT_NE(m.find("the gzip data hold 1000"), std::string::npos) << m;
  // A header that asks for far more samples than the stream can hold (64 GB): an error, not an allocation.
  write_bytes(tmp.file("huge.nrrd"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4000 4000 4000\nencoding: gzip\n\n" +
                                         gzip(std::string(1000, 'x')));
  m = parse_error_message([&] { read_nrrd(tmp.file("huge.nrrd")); });
  EXPECT_NE(m.find("the gzip data hold 1000"), std::string::npos) << m;
  write_bytes(tmp.file("huge_raw.nrrd"),
              "NRRD0004\ntype: float\ndimension: 3\nsizes: 4000 4000 4000\nendian: little\nencoding: raw\n\n1234");
  m = parse_error_message([&] { read_nrrd(tmp.file("huge_raw.nrrd")); });
  EXPECT_NE(m.find("data truncated"), std::string::npos) << m;
  write_bytes(tmp.file("last.nhdr"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n"
                                     "byte skip: -1\ndata file: v.raw.gz\n");
  m = parse_error_message([&] { read_nrrd(tmp.file("last.nhdr")); });
  EXPECT_NE(m.find("'byte skip: -1' is only allowed with raw encoding"), std::string::npos) << m;
}

TEST(VolumeIO, NrrdErrorsNameFieldOrByte) {
  TempDir tmp;
  const std::string good = read_bytes((kVolumes / "ironProt.nrrd").string());
  ASSERT_FALSE(good.empty()) << "test data missing: " << kVolumes;
  const std::size_t data_at = nrrd_data_offset(good);
  // Truncated: the message gives where the data starts and where the file ends.
  write_bytes(tmp.file("cut.nrrd"), good.substr(0, good.size() - 1000));
  std::string m = parse_error_message([&] { read_nrrd(tmp.file("cut.nrrd")); });
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
  EXPECT_NE(m.find("bytes " + std::to_string(data_at) + " to " + std::to_string(data_at + 68 * 68 * 68)),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("ends at byte " + std::to_string(good.size() - 1000)), std::string::npos) << m;
  // Header cut before the data.
  write_bytes(tmp.file("head.nrrd"), good.substr(0, good.find("encoding: raw\n") + 14));
  m = parse_error_message([&] { read_nrrd(tmp.file("head.nrrd")); });
  EXPECT_NE(m.find("no data"), std::string::npos) << m;

  struct Case {
    std::string header, expect;
  };
  const std::string base = "type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n";
  for (const Case& c : std::vector<Case>{
           {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2\nencoding: raw\n", "line 4: sizes: expected 3 sizes"},
           {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 0 2\nencoding: raw\n", "line 4: sizes: '0'"},
           {"NRRD0004\ntype: quaternion\n", "line 2: type: unknown sample type 'quaternion'"},
           {"NRRD0004\ntype: uchar\ndimension: 4\n", "line 3: dimension: 4 is not supported"},
           {"NRRD0004\n" + base + "space directions: (1,0.5,0) (0,1,0) (0,0,1)\n",
            "line 6: space directions: only axis-aligned"},
           {"NRRD0004\n" + base + "space directions: (1,0,0) (0,-1,0) (0,0,1)\n",
            "spacing of axis 1 must be finite and > 0"},
           {"NRRD0004\n" + base + "space origin: (1,x,0)\n", "line 6: space origin: 'x'"},
           {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n",
            "line 5: encoding: 'bzip2' is not supported (raw, ascii or gzip)"},
           {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n\n12345678", "lacks the required field 'encoding'"},
           {"NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n", "lacks the field 'endian'"},
           {"NRRD0004\ntype uchar\n", "line 2: expected 'field: value'"},
           {"P6\n2 2\n", "not a NRRD file"},
           {"NRRD0004\n" + base + "\n1234", "data truncated"},
           {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n1 2 3 4 5 6 seven 8\n",
            "sample 6 at byte"},
           {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n1 2 3              \n", "found 3"},
           {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n1 2 3\n",
            "expected 8 numbers, but the 6 bytes of text from byte 64 hold at most 3"},
           // Checked before the samples are allocated: 256 GB of floats would not fit.
           {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4000 4000 4000\nencoding: ascii\n\n1 2 3\n",
            "expected 64000000000 numbers"},
       }) {
    write_bytes(tmp.file("bad.nrrd"), c.header);
    m = parse_error_message([&] { read_nrrd(tmp.file("bad.nrrd")); });
    EXPECT_NE(m.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << m;
  }
  m = parse_error_message([&] { read_nrrd(tmp.file("missing.nrrd")); });
  EXPECT_NE(m.find("no such file"), std::string::npos) << m;
  m = parse_error_message([&] { read_volume(tmp.file("v.xyz")); });
  EXPECT_NE(m.find("unknown volume format"), std::string::npos) << m;
}

TEST(VolumeIO, VtkStructuredPointsMatchesNrrd) {
  TempDir tmp;
  // ironProt as its source file was: VTK 1.0, BINARY, ASPECT_RATIO, uchar.
  const std::string nrrd = read_bytes((kVolumes / "ironProt.nrrd").string());
  ASSERT_FALSE(nrrd.empty()) << "test data missing: " << kVolumes;
  const std::string samples = nrrd.substr(nrrd_data_offset(nrrd));
  write_bytes(tmp.file("iron.vtk"),
              "# vtk DataFile Version 1.0\nIron protein\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 68 68 68\n"
              "ASPECT_RATIO 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 314432\nSCALARS scalars unsigned_char\n"
              "LOOKUP_TABLE default\n" +
                  samples + "\n");
  const Volume a = read_nrrd((kVolumes / "ironProt.nrrd").string()), b = read_volume(tmp.file("iron.vtk"));
  EXPECT_EQ(b.dims, a.dims);
  EXPECT_EQ(b.values, a.values);

  // Big-endian float32 with spacing and origin, and the same as ASCII.
  const Volume v = small_random_volume(3, 2, 2, 7);
  std::string header =
      "# vtk DataFile Version 3.0\nrandom\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 2 2\n"
      "SPACING 0.5 1.25 2\nORIGIN -1 3.5 0.25\nPOINT_DATA 12\nSCALARS f float 1\nLOOKUP_TABLE default\n";
  std::string be;
  for (float x : v.values) {
    uint32_t bits;
    std::memcpy(&bits, &x, 4);
    for (int s = 24; s >= 0; s -= 8) be.push_back(char((bits >> s) & 0xff));
  }
  write_bytes(tmp.file("f.vtk"), header + be);
  Volume w = read_vtk(tmp.file("f.vtk"));
  EXPECT_EQ(w.values, v.values);
  EXPECT_EQ(w.spacing, v.spacing);
  EXPECT_EQ(w.origin, v.origin);
  std::string ascii = "# vtk DataFile Version 3.0\nrandom\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 2 2\n"
                      "SPACING 0.5 1.25 2\nORIGIN -1 3.5 0.25\nPOINT_DATA 12\nSCALARS f double\n";
  char buf[64];
  for (float x : v.values) {
    std::snprintf(buf, sizeof buf, "%.9g ", double(x));
    ascii += buf;
  }
  write_bytes(tmp.file("a.vtk"), ascii);
  EXPECT_EQ(read_vtk(tmp.file("a.vtk")).values, v.values);

  // Errors.
  write_bytes(tmp.file("cut.vtk"), (header + be).substr(0, header.size() + 20));
  std::string m = parse_error_message([&] { read_vtk(tmp.file("cut.vtk")); });
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
  EXPECT_NE(m.find("bytes " + std::to_string(header.size()) + " to " + std::to_string(header.size() + 48)),
            std::string::npos)
      << m;
  struct Case {
    std::string text, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"# vtk DataFile Version 3.0\nt\nBINARY\nDATASET STRUCTURED_GRID\n",
            "line 4: only DATASET STRUCTURED_POINTS"},
           {"# vtk DataFile Version 3.0\nt\nUTF8\n", "line 3: expected ASCII or BINARY"},
           {"# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2\n", "line 5: DIMENSIONS"},
           {"# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nSPACING 1 0 1\n",
            "line 6: SPACING: spacing of axis 1 must be > 0"},
           {"# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 9\n"
            "SCALARS s float\n1 2 3 4 5 6 7 8 9\n",
            "POINT_DATA 9 does not match DIMENSIONS 2 x 2 x 2 = 8"},
           {"# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\n"
            "VECTORS v float\n",
            "line 7: unexpected 'VECTORS'"},
           {"# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\n"
            "SCALARS s float 3\n",
            "line 7: SCALARS with 3 components"},
           {"# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\n"
            "SCALARS s bit\n",
            "SCALARS type 'bit' is not supported"},
           {"# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n",
            "truncated VTK header"},
           {"# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4000 4000 4000\n"
            "POINT_DATA 64000000000\nSCALARS s float\n1 2 3\n",
            "expected 64000000000 numbers, but the 6 bytes of text"},
           {"hello\n", "not a VTK legacy file"},
       }) {
    write_bytes(tmp.file("bad.vtk"), c.text);
    m = parse_error_message([&] { read_vtk(tmp.file("bad.vtk")); });
    EXPECT_NE(m.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << m;
  }
}

TEST(VolumeIO, VdbRoundTripAndBlenderPlacement) {
  TempDir tmp;
  const Volume v = small_random_volume(5, 4, 3, 2);
  write_vdb(tmp.file("v.vdb"), v);
  const Volume w = read_volume(tmp.file("v.vdb"));  // by extension
  EXPECT_EQ(w.dims, v.dims);
  EXPECT_EQ(w.spacing, v.spacing);
  EXPECT_EQ(w.origin, v.origin);
  EXPECT_EQ(w.values, v.values);
  // What Blender reads: one float grid "density" whose voxel (i, j, k) lies at the sample's position.
  openvdb::initialize();
  openvdb::io::File file(tmp.file("v.vdb"));
  file.open();
  const auto grids = file.getGrids();
  ASSERT_EQ(grids->size(), 1u);
  const auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>((*grids)[0]);
  ASSERT_TRUE(grid);
  EXPECT_EQ(grid->getName(), "density");
  EXPECT_EQ(grid->activeVoxelCount(), openvdb::Index64(v.num_samples()));
  const openvdb::Vec3d p = grid->transform().indexToWorld(openvdb::Coord(4, 3, 2));
  const Vec3 q = v.position(4, 3, 2);
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(p[a], q[std::size_t(a)]);
  EXPECT_EQ(grid->tree().getValue(openvdb::Coord(4, 3, 2)), v.at(4, 3, 2));
  // Spacing and origin bit for bit, also where they are not binary fractions.
  Volume fine = v;
  fine.spacing = {0.05, 0.06, 0.04};
  fine.origin = {-0.9, -1.1, -0.7};
  write_vdb(tmp.file("fine.vdb"), fine);
  EXPECT_EQ(read_vdb(tmp.file("fine.vdb")).spacing, fine.spacing);
  EXPECT_EQ(read_vdb(tmp.file("fine.vdb")).origin, fine.origin);
  // Another grid name, and a shared volume through both formats.
  write_vdb(tmp.file("h.vdb"), read_nrrd((kVolumes / "hydrogen.nrrd").string()), "hydrogen");
  EXPECT_EQ(read_vdb(tmp.file("h.vdb"), "hydrogen").values, read_nrrd((kVolumes / "hydrogen.nrrd").string()).values);
}

TEST(VolumeIO, VdbSparseDoubleGridsAndErrors) {
  TempDir tmp;
  openvdb::initialize();
  // A sparse double grid beside a vector grid: the dense box of the active
  // voxels, the background inside it, the first scalar grid by default.
  auto sparse = openvdb::DoubleGrid::create(-3.0);
  sparse->setName("sdf");
  sparse->tree().setValue(openvdb::Coord(10, -2, 5), 1.5);
  sparse->tree().setValue(openvdb::Coord(12, -1, 5), 2.5);
  openvdb::Mat4d m = openvdb::Mat4d::identity();
  m(0, 0) = 0.5;
  m(1, 1) = 0.25;
  m(2, 2) = 2;
  m(3, 0) = 1;
  m(3, 1) = -1;
  m(3, 2) = 0.5;
  sparse->setTransform(openvdb::math::Transform::createLinearTransform(m));
  auto velocity = openvdb::Vec3SGrid::create();
  velocity->setName("velocity");
  velocity->tree().setValue(openvdb::Coord(0, 0, 0), openvdb::Vec3s(1, 0, 0));
  openvdb::io::File(tmp.file("mixed.vdb")).write({velocity, sparse});
  const Volume v = read_vdb(tmp.file("mixed.vdb"));
  EXPECT_EQ(v.dims, (std::array<std::size_t, 3>{3, 2, 1}));
  EXPECT_EQ(v.spacing, (Vec3{0.5, 0.25, 2}));
  EXPECT_EQ(v.origin, (Vec3{1 + 10 * 0.5, -1 - 2 * 0.25, 0.5 + 5 * 2}));
  EXPECT_EQ(std::vector<float>(v.values.begin(), v.values.end()), (std::vector<float>{1.5f, -3, -3, -3, -3, 2.5f}));
  // The same for a float grid, which is copied into the volume's samples directly.
  auto sparse_float = openvdb::FloatGrid::create(7.0f);
  sparse_float->setName("fog");
  sparse_float->tree().setValue(openvdb::Coord(0, 0, 0), 1.0f);
  sparse_float->tree().setValue(openvdb::Coord(2, 0, 1), 2.0f);
  openvdb::io::File(tmp.file("fog.vdb")).write({sparse_float});
  const Volume fog = read_vdb(tmp.file("fog.vdb"), "fog");
  EXPECT_EQ(fog.dims, (std::array<std::size_t, 3>{3, 1, 2}));
  EXPECT_EQ(std::vector<float>(fog.values.begin(), fog.values.end()), (std::vector<float>{1, 7, 7, 7, 7, 2}));
  EXPECT_NE(parse_error_message([&] { read_vdb(tmp.file("mixed.vdb"), "velocity"); })
                .find("grid 'velocity' holds vec3s values; surfvol reads float or double grids"),
            std::string::npos);
  EXPECT_NE(parse_error_message([&] { read_vdb(tmp.file("mixed.vdb"), "temperature"); })
                .find("no grid named 'temperature'; the file holds sdf (double), velocity (vec3s)"),
            std::string::npos);
  // Only vector grids; a rotated grid; an empty grid; not a VDB file; a missing file.
  openvdb::io::File(tmp.file("vectors.vdb")).write({velocity});
  EXPECT_NE(parse_error_message([&] { read_vdb(tmp.file("vectors.vdb")); })
                .find("no float or double grid; the file holds velocity (vec3s)"),
            std::string::npos);
  auto rotated = openvdb::FloatGrid::create();
  rotated->tree().setValue(openvdb::Coord(0, 0, 0), 1.f);
  rotated->transform().postRotate(0.3, openvdb::math::Z_AXIS);
  openvdb::io::File(tmp.file("rotated.vdb")).write({rotated});
  EXPECT_NE(parse_error_message([&] { read_vdb(tmp.file("rotated.vdb")); }).find("rotated or sheared"),
            std::string::npos);
  openvdb::io::File(tmp.file("empty.vdb")).write({openvdb::FloatGrid::create()});
  EXPECT_NE(parse_error_message([&] { read_vdb(tmp.file("empty.vdb")); }).find("has no active voxels"),
            std::string::npos);
  write_bytes(tmp.file("text.vdb"), "not a vdb file\n");
  EXPECT_NE(parse_error_message([&] { read_vdb(tmp.file("text.vdb")); }).find("text.vdb: cannot read as OpenVDB"),
            std::string::npos);
  EXPECT_NE(parse_error_message([&] { read_volume(tmp.file("missing.vdb")); }).find("missing.vdb: cannot read"),
            std::string::npos);
  // A sparse grid whose active voxels lie far apart is refused before allocating the box.
  auto far = openvdb::FloatGrid::create();
  far->tree().setValue(openvdb::Coord(0, 0, 0), 1.f);
  far->tree().setValue(openvdb::Coord(5000, 5000, 5000), 1.f);
  openvdb::io::File(tmp.file("far.vdb")).write({far});
  try {
    read_vdb(tmp.file("far.vdb"));
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("span 5001 x 5001 x 5001 samples"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_vdb(tmp.file("x.vdb"), small_random_volume(2, 2, 2, 3), ""), InvalidInput);
  EXPECT_NE(parse_error_message([&] { write_vdb(tmp.file("no/such/dir.vdb"), small_random_volume(2, 2, 2, 3)); })
                .find("dir.vdb: cannot write"),
            std::string::npos);
}

TEST(VolumeIO, RawWithLayout) {
  TempDir tmp;
  const std::string nrrd = read_bytes((kVolumes / "hydrogen.nrrd").string());
  ASSERT_FALSE(nrrd.empty()) << "test data missing: " << kVolumes;
  const std::size_t at = nrrd_data_offset(nrrd);
  write_bytes(tmp.file("h.raw"), nrrd.substr(at));
  RawLayout layout;
  layout.dims = {64, 64, 64};
  layout.type = parse_voxel_type("float");
  layout.spacing = {0.5, 0.5, 1};
  const Volume r = read_raw(tmp.file("h.raw"), layout);
  EXPECT_EQ(r.values, read_nrrd((kVolumes / "hydrogen.nrrd").string()).values);
  EXPECT_EQ(r.spacing, layout.spacing);
  // The whole NRRD file read as raw with the header skipped.
  layout.header_bytes = at;
  EXPECT_EQ(read_raw((kVolumes / "hydrogen.nrrd").string(), layout).values, r.values);
  // Big-endian uint16.
  write_bytes(tmp.file("b.raw"), std::string("\x01\x02\xff\xfe", 4));
  RawLayout b;
  b.dims = {2, 1, 1};
  b.type = VoxelType::UInt16;
  b.byte_order = ByteOrder::Big;
  EXPECT_EQ(read_raw(tmp.file("b.raw"), b).values, (detail::HugePageVector<float>{258, 65534}));
  // Wrong sizes both ways.
  b.dims = {3, 1, 1};
  std::string m = parse_error_message([&] { read_raw(tmp.file("b.raw"), b); });
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
  EXPECT_NE(m.find("ends at byte 4"), std::string::npos) << m;
  b.dims = {1, 1, 1};
  m = parse_error_message([&] { read_raw(tmp.file("b.raw"), b); });
  EXPECT_NE(m.find("2 more than"), std::string::npos) << m;
  EXPECT_THROW(parse_voxel_type("complex"), InvalidInput);
}

TEST(VolumeIO, ValidateVolume) {
  Volume v = small_random_volume(2, 3, 4, 3);
  EXPECT_NO_THROW(validate_volume(v, true));
  v.values[v.index(1, 2, 3)] = std::nanf("");
  try {
    validate_volume(v, true);
    FAIL() << "NaN sample accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("(1, 2, 3)"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(validate_volume(v, false));
  v.spacing[2] = 0;
  EXPECT_THROW(validate_volume(v, false), InvalidInput);
  v = small_random_volume(2, 3, 4, 3);
  v.values.pop_back();
  EXPECT_THROW(validate_volume(v, false), InvalidInput);
}
