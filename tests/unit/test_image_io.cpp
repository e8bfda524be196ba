// Tests of image output and input (image/image_io.h, docs/FORMAT.md "Output") and of contact sheets
// (image/contact_sheet.h): 8-bit sRGB bytes exactly per the contract, float formats exact, RGBE within its
// precision, failed writes leave nothing behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/error.h"
#include "image/contact_sheet.h"
#include "image/image_io.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, removed afterwards.
class ImageIo : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("phongcl_test_image_io_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    return names;
  }
};

// The contract's 8-bit value, written out independently of the implementation.
int contract_byte(double v) {
  v = v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v);
  const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
  return int(std::round(255.0 * s));
}

std::vector<std::uint8_t> raw_bytes(const fs::path& file, int* channels = nullptr) {
  auto in = OIIO::ImageInput::open(file.string());
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec spec = in->spec();
  EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT8);
  if (channels) *channels = spec.nchannels;
  std::vector<std::uint8_t> b(std::size_t(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, b.data()));
  return b;
}

Image ramp(int w, int h, const std::vector<float>& values) {
  Image img(w, h);
  for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = values[i % values.size()];
  return img;
}

TEST_F(ImageIo, PngBytesFollowTheContract) {
  // 0, the breakpoint 0.0031308 and its neighbours, mid-grey, 1, above 1 (clamps), negative (clamps), and others.
  const std::vector<float> v = {0.0f,  0.0031308f, 0.0031309f, 0.5f,   1.0f,  1.5f,  -0.5f, 1e-4f,
                                0.04f, 0.2f,       0.7354f,    0.999f, 1e30f, -1e30f, 0.0001f};
  const Image img = ramp(int(v.size()), 3, v);
  write_image(img, dir / "a.png");
  int channels = 0;
  const auto b = raw_bytes(dir / "a.png", &channels);
  ASSERT_EQ(channels, 3);
  ASSERT_EQ(b.size(), img.rgb.size());
  for (std::size_t i = 0; i < b.size(); ++i) ASSERT_EQ(int(b[i]), contract_byte(img.rgb[i])) << img.rgb[i];
  // Known values of the formula: srgb(0.0031308) * 255 = 10.3, srgb(0.5) * 255 = 187.5 (rounds up).
  EXPECT_EQ(int(b[0]), 0);
  EXPECT_EQ(int(b[1]), 10);
  EXPECT_EQ(int(b[3]), 188);
  EXPECT_EQ(int(b[4]), 255);
  EXPECT_EQ(int(b[5]), 255);
  EXPECT_EQ(int(b[6]), 0);
  EXPECT_EQ(listing(), std::vector<std::string>{"a.png"});  // no temporary left
}

TEST_F(ImageIo, OtherEightBitFormats) {
  const Image img = ramp(7, 5, {0.0f, 0.25f, 0.5f, 1.0f, 2.0f, 0.01f});
  for (const char* name : {"a.bmp", "a.tga"}) {
    write_image(img, dir / name);
    const auto b = raw_bytes(dir / name);
    ASSERT_EQ(b.size(), img.rgb.size()) << name;
    for (std::size_t i = 0; i < b.size(); ++i) ASSERT_EQ(int(b[i]), contract_byte(img.rgb[i])) << name;
  }
  // JPEG is lossy: only check that it is written as an 8-bit file of the right size.
  write_image(img, dir / "a.jpg");
  const auto j = raw_bytes(dir / "a.jpg");
  ASSERT_EQ(j.size(), img.rgb.size());
}

TEST_F(ImageIo, EightBitReadDecodesExactly) {
  // Every byte value, written directly through OIIO, read back through read_image: decoding is the exact inverse,
  // so encoding the decoded value gives the byte back, and 0 and 255 map to 0 and 1.
  std::vector<std::uint8_t> bytes(256 * 3);
  for (int i = 0; i < 256 * 3; ++i) bytes[i] = std::uint8_t(i / 3);
  const fs::path f = dir / "all.png";
  {
    auto out = OIIO::ImageOutput::create(f.string());
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(f.string(), OIIO::ImageSpec(256, 1, 3, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, bytes.data()));
    ASSERT_TRUE(out->close());
  }
  const Image img = read_image(f);
  ASSERT_EQ(img.width, 256);
  EXPECT_EQ(img.rgb[0], 0.0f);
  EXPECT_EQ(img.rgb[255 * 3], 1.0f);
  for (int b = 0; b < 256; ++b) {
    ASSERT_EQ(contract_byte(img.rgb[b * 3]), b);
    if (b > 0) {
      ASSERT_LT(img.rgb[(b - 1) * 3], img.rgb[b * 3]);
    }
  }
  // srgb_encode is the contract's function without clamping.
  EXPECT_FLOAT_EQ(srgb_encode(0.5f), float(1.055 * std::pow(0.5, 1.0 / 2.4) - 0.055));
  EXPECT_FLOAT_EQ(srgb_encode(0.001f), 0.01292f);
  EXPECT_GT(srgb_encode(2.0f), 1.0f);
  // Writing the decoded image again reproduces the bytes.
  write_image(img, dir / "again.png");
  EXPECT_EQ(raw_bytes(dir / "again.png"), bytes);
}

TEST_F(ImageIo, GreyAndAlphaInputs) {
  const fs::path grey = dir / "grey.png", rgba = dir / "rgba.png";
  const std::uint8_t g[4] = {0, 64, 128, 255};
  const std::uint8_t c[8] = {10, 20, 30, 255, 200, 100, 50, 0};
  {
    auto out = OIIO::ImageOutput::create(grey.string());
    ASSERT_TRUE(out->open(grey.string(), OIIO::ImageSpec(4, 1, 1, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, g));
    out->close();
    out = OIIO::ImageOutput::create(rgba.string());
    ASSERT_TRUE(out->open(rgba.string(), OIIO::ImageSpec(2, 1, 4, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, c));
    out->close();
  }
  const Image gi = read_image(grey);
  ASSERT_EQ(gi.width, 4);
  for (int x = 0; x < 4; ++x) {
    EXPECT_EQ(gi.pixel(x, 0)[0], gi.pixel(x, 0)[1]);
    EXPECT_EQ(gi.pixel(x, 0)[0], gi.pixel(x, 0)[2]);
    EXPECT_EQ(contract_byte(gi.pixel(x, 0)[0]), g[x]);
  }
  const Image ci = read_image(rgba);
  ASSERT_EQ(ci.width, 2);
  for (int x = 0; x < 2; ++x)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(contract_byte(ci.pixel(x, 0)[k]), c[x * 4 + k]);
}

void expect_bitwise(const Image& a, const Image& b, const char* what) {
  ASSERT_EQ(a.width, b.width) << what;
  ASSERT_EQ(a.height, b.height) << what;
  for (std::size_t i = 0; i < a.rgb.size(); ++i)
    ASSERT_EQ(std::bit_cast<std::uint32_t>(a.rgb[i]), std::bit_cast<std::uint32_t>(b.rgb[i])) << what << " " << i;
}

const std::vector<float> float_values = {0.0f, 1e-8f, 0.1f, 0.5f, 1.0f, 123.456f, -0.25f, 3.0e30f, 1.17549435e-38f,
                                         0.3333333f, 7.0f, 65504.0f, 65520.0f};  // 65520 is not a half

TEST_F(ImageIo, ExrAndTiffStoreExactFloats) {
  const Image img = ramp(13, 4, float_values);
  for (const char* name : {"a.exr", "a.tif", "b.tiff"}) {
    write_image(img, dir / name);
    auto in = OIIO::ImageInput::open((dir / name).string());
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT) << name;  // 32-bit, not half
    in.reset();
    expect_bitwise(read_image(dir / name), img, name);
  }
}

TEST_F(ImageIo, HdrWithinRgbePrecision) {
  std::vector<float> v;
  for (int i = 0; i < 60; ++i) v.push_back(std::pow(1.7f, float(i - 30)));  // 1e-7 ... 8e6
  v.push_back(0.0f);
  v.push_back(1.0f);
  const Image img = ramp(31, 2, v);
  write_image(img, dir / "a.hdr");
  const Image back = read_image(dir / "a.hdr");
  ASSERT_EQ(back.width, img.width);
  ASSERT_EQ(back.height, img.height);
  // RGBE keeps 8 mantissa bits under an exponent shared by the pixel: each channel is within 2^-7 of the pixel's
  // largest channel (truncation to 1/256 of 2^e, with 2^e <= 2 * max).
  for (int p = 0; p < img.width * img.height; ++p) {
    const float* a = &img.rgb[p * 3];
    const float* b = &back.rgb[p * 3];
    const float m = std::max({a[0], a[1], a[2]});
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(b[c], a[c], m * 0x1p-7f) << p << " " << c;
  }
}

TEST_F(ImageIo, FailedWritesLeaveNothing) {
  const Image img = ramp(4, 4, {0.5f});
  // A folder that does not exist.
  try {
    write_image(img, dir / "missing" / "a.png");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing/a.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "missing"));
  // Unknown and missing extensions.
  EXPECT_THROW(write_image(img, dir / "a.unknownext"), InputError);
  EXPECT_THROW(write_image(img, dir / "noext"), InputError);
  EXPECT_TRUE(listing().empty());
  // The temporary was written, but the rename fails (the target is a non-empty folder): the temporary goes.
  fs::create_directories(dir / "busy.png");
  std::ofstream(dir / "busy.png" / "keep").put('x');
  EXPECT_THROW(write_image(img, dir / "busy.png"), InputError);
  EXPECT_EQ(listing(), std::vector<std::string>{"busy.png"});
  // Not a finite image: a broken invariant, not bad input; nothing written.
  Image bad = img;
  bad.rgb[5] = NAN;
  EXPECT_THROW(write_image(bad, dir / "nan.exr"), InvariantError);
  EXPECT_FALSE(fs::exists(dir / "nan.exr"));
  // An existing output is replaced whole.
  write_image(img, dir / "over.png");
  write_image(ramp(2, 2, {1.0f}), dir / "over.png");
  EXPECT_EQ(read_image(dir / "over.png").width, 2);
}

TEST_F(ImageIo, ReadErrors) {
  EXPECT_THROW(read_image(dir / "none.png"), InputError);
  std::ofstream(dir / "junk.png") << "not an image";
  EXPECT_THROW(read_image(dir / "junk.png"), InputError);
}

// Contact sheet: layout, exact tile copies, labels drawn (built-in font: exact glyph pixels).
TEST(ContactSheet, LayoutAndLabels) {
  auto solid = [](int w, int h, float r, float g, float b) {
    Image img(w, h);
    for (int i = 0; i < w * h; ++i) img.rgb[i * 3] = r, img.rgb[i * 3 + 1] = g, img.rgb[i * 3 + 2] = b;
    return img;
  };
  const std::vector<Image> tiles = {solid(20, 10, 1, 0, 0), solid(30, 12, 0, 1, 0), solid(10, 10, 0, 0, 1)};
  const int lh = contact_sheet_label_height;
  for (LabelFont font : {LabelFont::builtin, LabelFont::automatic}) {
    const Image s = contact_sheet(tiles, {"I", "uniform", "angle"}, 2, font);
    ASSERT_EQ(s.width, 60);
    ASSERT_EQ(s.height, 2 * (12 + lh));
    // Tiles centred at the top of their 30 x (12 + lh) cells.
    EXPECT_EQ(s.pixel(5, 0)[0], 1.0f);
    EXPECT_EQ(s.pixel(24, 9)[0], 1.0f);
    EXPECT_EQ(s.pixel(4, 0)[0], 0.0f);
    EXPECT_EQ(s.pixel(5, 10)[0], 0.0f);
    EXPECT_EQ(s.pixel(30, 0)[1], 1.0f);
    EXPECT_EQ(s.pixel(59, 11)[1], 1.0f);
    EXPECT_EQ(s.pixel(10, 12 + lh)[2], 1.0f);
    EXPECT_EQ(s.pixel(19, 12 + lh + 9)[2], 1.0f);
    EXPECT_EQ(s.pixel(9, 12 + lh)[2], 0.0f);
    // Every label band holds some text, and text stays inside the bands (tile rows unchanged elsewhere).
    for (int i = 0; i < 3; ++i) {
      const int x0 = (i % 2) * 30, y0 = (i / 2) * (12 + lh) + 12;
      float sum = 0.0f;
      for (int y = y0; y < y0 + lh; ++y)
        for (int x = x0; x < x0 + 30; ++x) sum += s.pixel(x, y)[0];
      EXPECT_GT(sum, 2.0f) << "label " << i;
    }
    for (int x = 30; x < 60; ++x)
      for (int y = 12 + lh; y < 2 * (12 + lh); ++y) EXPECT_EQ(s.pixel(x, y)[0], 0.0f);  // the empty fourth cell
    if (font == LabelFont::builtin) {
      // "I" (columns 0x00 0x41 0x7F 0x41 0x00) at 2x: its middle column is a bar 2 wide and 14 high, centred.
      const int left = (30 - 10) / 2, top = 12 + (lh - 14) / 2;
      for (int y = top; y < top + 14; ++y) {
        EXPECT_EQ(s.pixel(left + 4, y)[0], 1.0f);
        EXPECT_EQ(s.pixel(left + 5, y)[0], 1.0f);
      }
      EXPECT_EQ(s.pixel(left + 4, top - 1)[0], 0.0f);
      EXPECT_EQ(s.pixel(left, top + 6)[0], 0.0f);
    }
  }
  // Columns are clamped, missing labels are blank.
  const Image one_row = contact_sheet(tiles, {}, 99);
  EXPECT_EQ(one_row.width, 90);
  EXPECT_EQ(one_row.height, 12 + lh);
  EXPECT_THROW(contact_sheet({}, {}, 1), InvariantError);
}

}  // namespace
}  // namespace phongcl
