// Image input/output for map files: PNG through libpng, PGM/PPM through a small reader
// (Debian 12 has no libnetpbm development package).
//
// The PNG reader applies the same libpng transformations as SDL_image 1.2's IMG_png.c, the
// loader map_server uses, so that map_server's per-byte averaging sees the same bytes (see
// Image8 in map_io.hpp). It uses libpng's classic API, whose errors arrive by longjmp: that
// code lives in one C-style function whose frame holds no object with a destructor between
// setjmp and any longjmp.
#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "harmonic_nav/core/map_io.hpp"
#include "read_file.hpp"

namespace harmonic_nav {

namespace {

// ------------------------------------------------------------------------------------------
// PNG reading (classic libpng API, SDL_image's transformations)

struct PngSource {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t pos;
};

struct PngJob {
  // in
  PngSource src;
  std::size_t max_pixels;
  // out
  Image8* image;
  char error[256];
  std::jmp_buf jmp;
};

void pngErrorFn(png_structp png, png_const_charp msg) {
  PngJob* job = static_cast<PngJob*>(png_get_error_ptr(png));
  std::snprintf(job->error, sizeof(job->error), "%s", msg ? msg : "libpng error");
  std::longjmp(job->jmp, 1);
}

void pngWarningFn(png_structp, png_const_charp) {}

void pngReadFn(png_structp png, png_bytep out, png_size_t length) {
  PngJob* job = static_cast<PngJob*>(png_get_io_ptr(png));
  PngSource& s = job->src;
  if (length > s.size - s.pos) {
    png_error(png, "file truncated (image data ends early)");
  }
  std::memcpy(out, s.data + s.pos, length);
  s.pos += length;
}

// Returns true on success; on failure job->error holds the reason. Only trivially
// destructible locals live in this frame; the vectors written to belong to the caller.
bool decodePngJob(PngJob* job, std::vector<png_bytep>* rows) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, job, pngErrorFn, pngWarningFn);
  if (!png) {
    std::snprintf(job->error, sizeof(job->error), "cannot create libpng read struct");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(job->error, sizeof(job->error), "cannot create libpng info struct");
    return false;
  }
  if (setjmp(job->jmp)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, job, pngReadFn);
  png_set_user_limits(png, 0x7fffffff, 0x7fffffff);
  png_read_info(png, info);

  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0, interlace = 0;
  png_get_IHDR(png, info, &width, &height, &bit_depth, &color_type, &interlace, nullptr, nullptr);
  if (width == 0 || height == 0) png_error(png, "image has zero size");
  if (static_cast<unsigned long long>(width) * height > job->max_pixels) {
    std::snprintf(job->error, sizeof(job->error),
                  "image of %u x %u pixels exceeds the limit of %llu pixels", width, height,
                  static_cast<unsigned long long>(job->max_pixels));
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }

  // SDL_image 1.2 IMG_png.c, in the same order:
  png_set_strip_16(png);                                    // 16-bit: keep the high byte
  png_set_packing(png);                                     // 1/2/4-bit: one byte per sample
  if (color_type == PNG_COLOR_TYPE_GRAY) png_set_expand(png);  // grey 1/2/4-bit -> 0..255
  if (png_get_valid(png, info, PNG_INFO_tRNS)) {
    png_bytep trans = nullptr;
    int num_trans = 0;
    png_color_16p trans_colour = nullptr;
    png_get_tRNS(png, info, &trans, &num_trans, &trans_colour);
    if (color_type == PNG_COLOR_TYPE_PALETTE) {
      // A single fully transparent index (the rest opaque) becomes SDL's colour key and the
      // pixels stay indices; anything else expands the image to RGBA.
      int i = 0, t = -1;
      for (i = 0; i < num_trans; ++i) {
        if (trans[i] == 0) {
          if (t >= 0) break;
          t = i;
        } else if (trans[i] != 255) {
          break;
        }
      }
      if (i != num_trans) png_set_expand(png);
    }
    // grey and RGB with tRNS: SDL sets a colour key only; the bytes are unchanged.
  }
  if (color_type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);

  const int channels = png_get_channels(png, info);
  const png_size_t rowbytes = png_get_rowbytes(png, info);
  if (png_get_bit_depth(png, info) != 8 || channels < 1 || channels > 4 ||
      rowbytes != static_cast<png_size_t>(width) * static_cast<png_size_t>(channels)) {
    png_error(png, "unexpected pixel layout after conversion to 8 bits");
  }
  Image8* img = job->image;
  img->width = static_cast<int>(width);
  img->height = static_cast<int>(height);
  img->channels = channels;
  img->pixels.assign(static_cast<std::size_t>(rowbytes) * height, 0);
  rows->resize(height);
  for (png_uint_32 y = 0; y < height; ++y) (*rows)[y] = img->pixels.data() + y * rowbytes;
  png_read_image(png, rows->data());

  const int out_type = png_get_color_type(png, info);
  img->palette.clear();
  if (out_type == PNG_COLOR_TYPE_PALETTE && channels == 1) {
    png_colorp plte = nullptr;
    int num = 0;
    if (png_get_PLTE(png, info, &plte, &num) && plte) {
      img->palette.resize(static_cast<std::size_t>(num) * 3);
      for (int i = 0; i < num; ++i) {
        img->palette[3 * i] = plte[i].red;
        img->palette[3 * i + 1] = plte[i].green;
        img->palette[3 * i + 2] = plte[i].blue;
      }
    }
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

Image8 decodePng(const std::uint8_t* data, std::size_t size, const std::string& name,
                 std::size_t max_pixels) {
  Image8 image;
  std::vector<png_bytep> rows;
  PngJob job;
  job.src = PngSource{data, size, 0};
  job.max_pixels = max_pixels;
  job.image = &image;
  job.error[0] = '\0';
  if (!decodePngJob(&job, &rows)) throw InputError(name, "PNG", job.error);
  return image;
}

// ------------------------------------------------------------------------------------------
// Netpbm reading: PGM P2/P5 and PPM P3/P6.

class PnmReader {
 public:
  PnmReader(const std::uint8_t* data, std::size_t size, const std::string& name)
      : d_(data), n_(size), name_(name) {}

  Image8 read(std::size_t max_pixels) {
    const char kind = static_cast<char>(d_[1]);
    const bool ascii = kind == '2' || kind == '3';
    const int channels = (kind == '2' || kind == '5') ? 1 : 3;
    pos_ = 2;
    if (pos_ < n_ && !isSpace(d_[pos_]) && d_[pos_] != '#')
      fail("header", "expected whitespace after the magic number 'P" + std::string(1, kind) + "'");
    const unsigned long width = headerNumber("width");
    const unsigned long height = headerNumber("height");
    const unsigned long maxval = headerNumber("maxval");
    if (width == 0 || height == 0)
      fail("header", "image has zero size (" + std::to_string(width) + " x " +
                         std::to_string(height) + ")");
    if (maxval == 0 || maxval > 65535)
      fail("header", "maxval must be 1..65535, got " + std::to_string(maxval));
    if (width > max_pixels || height > max_pixels || width * height > max_pixels)
      fail("header", "image of " + std::to_string(width) + " x " + std::to_string(height) +
                         " pixels exceeds the limit of " + std::to_string(max_pixels) + " pixels");
    // Exactly one whitespace character ends the header of a binary file.
    if (pos_ >= n_) fail("header", "file truncated after maxval (no pixel data)");
    if (!isSpace(d_[pos_])) fail("header", "expected whitespace after maxval");
    ++pos_;

    const std::size_t samples = static_cast<std::size_t>(width) * height * channels;
    const std::size_t bytes_per_sample = maxval > 255 ? 2 : 1;
    Image8 img;
    img.width = static_cast<int>(width);
    img.height = static_cast<int>(height);
    img.channels = channels;
    if (!ascii) {
      const std::size_t need = samples * bytes_per_sample;
      if (n_ - pos_ < need)
        fail("pixel data", "file truncated: expected " + std::to_string(need) +
                               " bytes of pixel data, found " + std::to_string(n_ - pos_));
    } else if (n_ - pos_ < samples) {
      // Each ASCII sample takes at least one character: fail before allocating.
      fail("pixel data", "file truncated: " + std::to_string(samples) +
                             " samples expected, the file has only " +
                             std::to_string(n_ - pos_) + " bytes left");
    }
    img.pixels.resize(samples);
    if (!ascii && maxval == 255) {  // the common case: the bytes are the pixels
      std::memcpy(img.pixels.data(), d_ + pos_, samples);
      pos_ += samples;
      return img;
    }
    for (std::size_t i = 0; i < samples; ++i) {
      unsigned long v = 0;
      if (ascii) {
        v = rasterNumber(i, samples);
      } else if (bytes_per_sample == 2) {
        v = (static_cast<unsigned long>(d_[pos_]) << 8) | d_[pos_ + 1];  // big-endian
        pos_ += 2;
      } else {
        v = d_[pos_++];
      }
      if (v > maxval)
        fail("pixel " + std::to_string(i / channels),
             "sample value " + std::to_string(v) + " exceeds maxval " + std::to_string(maxval));
      img.pixels[i] = static_cast<std::uint8_t>(maxval == 255 ? v : v * 255 / maxval);
    }
    return img;
  }

 private:
  static bool isSpace(std::uint8_t c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  [[noreturn]] void fail(const std::string& where, const std::string& msg) const {
    throw InputError(name_, where, msg);
  }
  void skipSpaceAndComments() {
    while (pos_ < n_) {
      if (isSpace(d_[pos_])) {
        ++pos_;
      } else if (d_[pos_] == '#') {
        while (pos_ < n_ && d_[pos_] != '\n' && d_[pos_] != '\r') ++pos_;
      } else {
        break;
      }
    }
  }
  // A decimal number; returns false at the end of the data.
  bool number(unsigned long& v, std::string& bad) {
    skipSpaceAndComments();
    if (pos_ >= n_) return false;
    v = 0;
    const std::size_t start = pos_;
    while (pos_ < n_ && d_[pos_] >= '0' && d_[pos_] <= '9') {
      v = v * 10 + (d_[pos_] - '0');
      if (v > 1000000000UL) {
        bad = "number too large";
        return true;
      }
      ++pos_;
    }
    if (pos_ == start) {
      bad = "expected a decimal number, got '" + printable(d_[pos_]) + "'";
      return true;
    }
    if (pos_ < n_ && !isSpace(d_[pos_]) && d_[pos_] != '#') {
      bad = "expected whitespace after the number, got '" + printable(d_[pos_]) + "'";
      return true;
    }
    return true;
  }
  unsigned long headerNumber(const char* what) {
    unsigned long v = 0;
    std::string bad;
    if (!number(v, bad)) fail("header", std::string("file truncated before ") + what);
    if (!bad.empty()) fail("header", std::string(what) + ": " + bad);
    return v;
  }
  unsigned long rasterNumber(std::size_t i, std::size_t samples) {
    unsigned long v = 0;
    std::string bad;
    if (!number(v, bad))
      fail("pixel data", "file truncated: " + std::to_string(samples) +
                             " samples expected, found " + std::to_string(i));
    if (!bad.empty()) fail("sample " + std::to_string(i), bad);
    return v;
  }
  static std::string printable(std::uint8_t c) {
    if (c >= 0x20 && c < 0x7f) return std::string(1, static_cast<char>(c));
    char buf[8];
    std::snprintf(buf, sizeof(buf), "\\x%02x", c);
    return buf;
  }

  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t pos_ = 0;
  const std::string& name_;
};

// ------------------------------------------------------------------------------------------
// PNG writing (simplified API: errors are reported, not longjmp'd)

void writePngRaw(const std::string& path, int width, int height, std::uint32_t format,
                 const std::uint8_t* pixels, const std::uint8_t* colormap, int colormap_entries) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = format;
  image.colormap_entries = static_cast<png_uint_32>(colormap_entries);
  if (!png_image_write_to_file(&image, path.c_str(), 0, pixels, 0, colormap)) {
    const std::string msg = image.message[0] ? image.message : "unknown libpng error";
    png_image_free(&image);
    const int err = errno;
    throw InputError(path, "", "cannot write PNG: " + msg +
                                   (err ? std::string(" (") + std::strerror(err) + ")" : ""));
  }
}

}  // namespace

// ------------------------------------------------------------------------------------------

Image8 decodeImage(const std::uint8_t* data, std::size_t size, const std::string& name,
                   std::size_t max_pixels) {
  static const std::uint8_t kPngSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (data == nullptr || size == 0) throw InputError(name, "", "image file is empty");
  if (size >= 8 && std::memcmp(data, kPngSig, 8) == 0)
    return decodePng(data, size, name, max_pixels);
  if (size >= 2 && data[0] == 'P' &&
      (data[1] == '2' || data[1] == '5' || data[1] == '3' || data[1] == '6')) {
    return PnmReader(data, size, name).read(max_pixels);
  }
  std::string magic;
  for (std::size_t i = 0; i < size && i < 4; ++i) {
    char buf[8];
    std::snprintf(buf, sizeof(buf), "%02x", data[i]);
    magic += buf;
  }
  if (size >= 2 && data[0] == 'P' && (data[1] == '1' || data[1] == '4'))
    throw InputError(name, "header", "PBM bitmaps (P1/P4) are not supported; use PGM or PNG");
  throw InputError(
      name, "header",
      "not a PNG or PGM image (first bytes 0x" + magic + "; expected PNG signature or P2/P5)");
}

Image8 readImage(const std::string& path) {
  const std::string bytes = detail::readWholeFile(path, "image file");
  return decodeImage(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), path);
}

void writePng(const RgbImage& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw InputError(path, "", "cannot write PNG: RgbImage is empty or its buffer size (" +
                                   std::to_string(image.rgb.size()) + ") is not width*height*3");
  writePngRaw(path, image.width, image.height, PNG_FORMAT_RGB, image.rgb.data(), nullptr, 0);
}

void writePng(const Image8& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * image.channels)
    throw InputError(path, "", "cannot write PNG: Image8 is empty, has " +
                                   std::to_string(image.channels) +
                                   " channels, or its buffer size does not match");
  if (!image.palette.empty()) {
    if (image.channels != 1 || image.palette.size() % 3 != 0 || image.palette.size() > 256 * 3)
      throw InputError(path, "",
                       "cannot write PNG: palette images need 1 channel and <= 256 RGB entries");
    const int entries = static_cast<int>(image.palette.size() / 3);
    for (std::uint8_t v : image.pixels)
      if (v >= entries)
        throw InputError(path, "", "cannot write PNG: pixel index " + std::to_string(v) +
                                       " outside the palette of " + std::to_string(entries));
    writePngRaw(path, image.width, image.height, PNG_FORMAT_RGB_COLORMAP, image.pixels.data(),
                image.palette.data(), entries);
    return;
  }
  static const std::uint32_t kFormats[5] = {0, PNG_FORMAT_GRAY, PNG_FORMAT_GA, PNG_FORMAT_RGB,
                                            PNG_FORMAT_RGBA};
  writePngRaw(path, image.width, image.height, kFormats[image.channels], image.pixels.data(),
              nullptr, 0);
}

}  // namespace harmonic_nav
