// Image output and input through OpenImageIO 2.4 (docs/FORMAT.md "Output"): 8-bit formats get
// round(255 * srgb(clamp(v, 0, 1))) computed here in double (OIIO's colorconvert does not clamp), EXR and TIFF get
// linear 32-bit floats, HDR gets RGBE. Writes go to "<stem>.tmp-<pid><ext>" in the same folder and are renamed.
#include "image/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <system_error>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/error.h"

namespace phongcl {
namespace {

// The contract's srgb() in double: 12.92 v for v <= 0.0031308, else 1.055 v^(1/2.4) - 0.055.
double srgb_encode_d(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055; }

// Its exact inverse; the break point is srgb(0.0031308) itself, so encode(decode(s)) follows the same branch.
double srgb_decode_d(double s) {
  return s <= 12.92 * 0.0031308 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

std::uint8_t to_8bit(float v) {
  const double c = std::clamp(static_cast<double>(v), 0.0, 1.0);
  return static_cast<std::uint8_t>(std::round(255.0 * srgb_encode_d(c)));
}

std::string oiio_message(const std::string& own) {
  std::string m = own.empty() ? OIIO::geterror() : own;
  return m.empty() ? std::string("unknown OpenImageIO error") : m;
}

enum class Storage { srgb8, float32, rgbe };

// The format OIIO chose by extension decides the storage: OpenEXR and TIFF keep linear floats, Radiance HDR gets
// floats that its writer packs into RGBE, everything else (PNG, JPEG, BMP, Targa, PNM, ...) gets sRGB bytes.
Storage storage_for(const std::string& format_name) {
  if (format_name == "openexr" || format_name == "tiff") return Storage::float32;
  if (format_name == "hdr") return Storage::rgbe;
  return Storage::srgb8;
}

}  // namespace

float srgb_encode(float linear) { return static_cast<float>(srgb_encode_d(linear)); }

void check_image_format(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext.empty() || ext == ".")
    throw InputError("cannot write image '" + file.string() + "': no file extension to choose the format by");
  // create() only looks the extension up in OIIO's writer table: no file is touched.
  auto out = OIIO::ImageOutput::create(file.string());
  if (!out)
    throw InputError("cannot write image '" + file.string() + "': no image format for the extension '" + ext +
                     "' (e.g. .png, .jpg, .exr, .tif, .hdr)");
}

void write_image_as(const Image& image, const std::filesystem::path& tmp, const std::filesystem::path& file) {
  PHONGCL_CHECK(image.width > 0 && image.height > 0, "write_image: empty image");
  PHONGCL_CHECK(image.rgb.size() == std::size_t(image.width) * std::size_t(image.height) * 3,
                "write_image: pixel array does not match the size");
  // docs/FORMAT.md "Output": no pixel is ever NaN or infinite; one reaching the writer is a bug upstream.
  PHONGCL_CHECK(std::all_of(image.rgb.begin(), image.rgb.end(), [](float v) { return std::isfinite(v); }),
                "write_image: non-finite pixel value");
  auto fail = [&](const std::string& why) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);  // best effort: the temporary may not exist
    throw InputError("cannot write image '" + file.string() + "': " + why);
  };
  check_image_format(file);
  // The writer is chosen by the user's name; `tmp` keeps the same extension last, so OIIO agrees on it.
  auto out = OIIO::ImageOutput::create(file.string());
  if (!out) fail(oiio_message(""));
  const Storage storage = storage_for(out->format_name());

  const std::size_t n = image.rgb.size();
  std::vector<std::uint8_t> bytes;
  std::vector<float> floats;
  OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT;
  const void* data = nullptr;
  if (storage == Storage::srgb8) {
    bytes.resize(n);
    for (std::size_t i = 0; i < n; ++i) bytes[i] = to_8bit(image.rgb[i]);
    type = OIIO::TypeDesc::UINT8;
    data = bytes.data();
  } else if (storage == Storage::rgbe) {
    // RGBE has no sign: negative values (none in a rendered image) are stored as 0 rather than as garbage.
    floats.resize(n);
    for (std::size_t i = 0; i < n; ++i) floats[i] = std::max(image.rgb[i], 0.0f);
    data = floats.data();
  } else {
    data = image.rgb.data();
  }

  OIIO::ImageSpec spec(image.width, image.height, 3, type);
  spec.attribute("oiio:ColorSpace", storage == Storage::srgb8 ? "sRGB" : "Linear");
  // OIIO's messages name the file it opened (the temporary): replace that name with the user's.
  const auto own_name = [&](std::string m) {
    for (std::size_t at; (at = m.find(tmp.string())) != std::string::npos;) m.replace(at, tmp.string().size(), file.string());
    return m;
  };
  if (!out->open(tmp.string(), spec)) {
    const std::string m = own_name(oiio_message(out->geterror()));
    out.reset();
    fail(m);
  }
  const bool written = out->write_image(type, data);
  const bool closed = out->close();
  if (!written || !closed) {
    const std::string m = own_name(oiio_message(out->geterror()));
    out.reset();
    fail(m);
  }
}

void write_image(const Image& image, const std::filesystem::path& file) {
  check_image_format(file);
  // The real extension stays last so OIIO picks the same writer for the temporary as for the final name.
  const std::filesystem::path tmp = file.parent_path() / (file.stem().string() + ".tmp-" +
                                                          std::to_string(::getpid()) + file.extension().string());
  write_image_as(image, tmp, file);
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError("cannot write image '" + file.string() + "': " + ec.message());
  }
}

Image read_image(const std::filesystem::path& file) {
  // Keep colour channels as stored where alpha is 0 (OIIO would otherwise premultiply by alpha on input).
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(file.string(), &config);
  if (!in) throw InputError("cannot read image '" + file.string() + "': " + oiio_message(""));
  const OIIO::ImageSpec& spec = in->spec();
  const int channels = spec.nchannels;
  if (spec.width <= 0 || spec.height <= 0 || channels <= 0)
    throw InputError("cannot read image '" + file.string() + "': empty image");
  const std::size_t pixels = std::size_t(spec.width) * std::size_t(spec.height);

  // Integer pixels are sRGB-coded (8-bit PNG/JPEG/..., and by the same convention 16-bit PNG); float and half
  // pixels (EXR, TIFF float, HDR) are linear as stored. 8-bit values are decoded from the exact byte b / 255.
  const OIIO::TypeDesc stored = spec.format;
  const bool is_8bit = stored == OIIO::TypeDesc::UINT8;
  const bool srgb = !stored.is_floating_point();
  std::vector<float> values(pixels * channels);
  bool ok;
  if (is_8bit) {
    std::vector<std::uint8_t> bytes(pixels * channels);
    ok = in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, bytes.data());
    float table[256];  // decoded in double from the exact b / 255
    for (int b = 0; b < 256; ++b) table[b] = float(srgb_decode_d(b / 255.0));
    for (std::size_t i = 0; i < bytes.size(); ++i) values[i] = table[bytes[i]];
  } else {
    ok = in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, values.data());
    if (srgb)
      for (float& v : values) v = float(srgb_decode_d(v));
  }
  if (!ok) throw InputError("cannot read image '" + file.string() + "': " + oiio_message(in->geterror()));
  in->close();
  if (!std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); }))
    throw InputError("image '" + file.string() + "' holds NaN or infinite values");

  Image image(spec.width, spec.height);
  for (std::size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c)  // the first three channels; grey (or grey + alpha) replicated
      image.rgb[p * 3 + c] = values[p * channels + (channels >= 3 ? c : 0)];
  return image;
}

}  // namespace phongcl
