#include "semloc/util/image_codec.h"

#include <jpeglib.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <csetjmp>
#include <cstdint>
#include <cstdio>  // before jpeglib.h, which uses FILE and size_t
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

// libpng and libjpeg report errors by longjmp. Every function below that calls setjmp holds
// only plain C objects of its own (no destructors to skip): the Mats, vectors and strings it
// fills belong to its caller, which owns the libraries' structs through a guard.

namespace semloc {

namespace {

bool startsWith(std::string_view bytes, std::string_view magic) {
  return bytes.substr(0, magic.size()) == magic;
}

// ---- PNG -------------------------------------------------------------------------------------

struct PngSource {
  const unsigned char* data;
  size_t left;
};

void pngRead(png_structp png, png_bytep out, png_size_t n) {
  auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
  if (n > src->left) png_error(png, "truncated");
  std::memcpy(out, src->data, n);
  src->data += n;
  src->left -= n;
}

void pngWarning(png_structp, png_const_charp) {}
void pngError(png_structp png, png_const_charp) { png_longjmp(png, 1); }

struct PngReadGuard {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngReadGuard() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

// The decoders' limit: an image of more than `max` pixels is refused after its header is read,
// before anything is allocated for it; its size goes to *refused.
struct PixelLimit {
  int64_t max = kMaxDecodePixels;
  cv::Size* refused = nullptr;

  bool allows(uint64_t width, uint64_t height) const {
    if (width * height <= static_cast<uint64_t>(max)) return true;
    if (refused) *refused = cv::Size(static_cast<int>(width), static_cast<int>(height));
    return false;
  }
};

// Reads the header and sets the transforms to 8-bit gray or 8-bit gray/BGR; false on an error.
bool pngBegin(png_structp png, png_infop info, bool gray, const PixelLimit& limit, cv::Size* size,
              int* channels) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  png_uint_32 width = 0, height = 0;
  int depth = 0, type = 0;
  png_get_IHDR(png, info, &width, &height, &depth, &type, nullptr, nullptr, nullptr);
  if (!limit.allows(width, height)) return false;
  if (depth == 16) png_set_strip_16(png);
  png_set_strip_alpha(png);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((type & PNG_COLOR_MASK_COLOR) == 0 && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if ((type & PNG_COLOR_MASK_COLOR) != 0) {
    if (gray)
      png_set_rgb_to_gray(png, PNG_ERROR_ACTION_NONE, 0.299, 0.587);
    else
      png_set_bgr(png);
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  *size = cv::Size(static_cast<int>(width), static_cast<int>(height));
  *channels = png_get_channels(png, info);
  return png_get_bit_depth(png, info) == 8 && (*channels == 1 || *channels == 3);
}

bool pngRows(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

// libpng takes non-const rows for writing too; it does not write through them there.
std::vector<png_bytep> rowPointers(const cv::Mat& image) {
  std::vector<png_bytep> rows(static_cast<size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y)
    rows[static_cast<size_t>(y)] = const_cast<png_bytep>(image.ptr<png_byte>(y));
  return rows;
}

cv::Mat decodePng(std::string_view bytes, bool gray, const PixelLimit& limit) {
  PngReadGuard g;
  g.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, pngError, pngWarning);
  if (!g.png) return {};
  g.info = png_create_info_struct(g.png);
  if (!g.info) return {};
  PngSource src{reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()};
  png_set_read_fn(g.png, &src, pngRead);
  cv::Size size;
  int channels = 0;
  if (!pngBegin(g.png, g.info, gray, limit, &size, &channels)) return {};
  cv::Mat image(size, CV_8UC(channels));
  std::vector<png_bytep> rows = rowPointers(image);
  if (!pngRows(g.png, rows.data())) return {};
  return image;
}

void pngWrite(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}
void pngFlush(png_structp) {}

struct PngWriteGuard {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngWriteGuard() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

bool pngEncodeRows(png_structp png, png_infop info, cv::Size size, int depth, int channels,
                   int compression, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  const int type = channels == 1   ? PNG_COLOR_TYPE_GRAY
                   : channels == 3 ? PNG_COLOR_TYPE_RGB
                                   : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_compression_level(png, compression);
  png_set_compression_strategy(png, Z_RLE);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, static_cast<png_uint_32>(size.width),
               static_cast<png_uint_32>(size.height), depth, type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  if (channels >= 3) png_set_bgr(png);
  if (depth == 16 && std::endian::native == std::endian::little) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

// ---- JPEG ------------------------------------------------------------------------------------

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
};

void jpegErrorExit(j_common_ptr c) { std::longjmp(reinterpret_cast<JpegError*>(c->err)->jump, 1); }
void jpegMessage(j_common_ptr) {}
void jpegEmit(j_common_ptr, int) {}

void installJpegErrors(JpegError* err) {
  jpeg_std_error(&err->mgr);
  err->mgr.error_exit = jpegErrorExit;
  err->mgr.output_message = jpegMessage;
  err->mgr.emit_message = jpegEmit;
}

struct JpegReadGuard {
  jpeg_decompress_struct d{};
  bool created = false;
  ~JpegReadGuard() {
    if (created) jpeg_destroy_decompress(&d);
  }
};

bool jpegBegin(jpeg_decompress_struct* d, JpegError* err, std::string_view bytes, bool gray,
               const PixelLimit& limit, cv::Size* size, int* channels) {
  if (setjmp(err->jump)) return false;
  jpeg_mem_src(d, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(d, TRUE);
  if (d->num_components != 1 && d->num_components != 3) return false;
  if (!limit.allows(d->image_width, d->image_height)) return false;
  const bool one = gray || d->num_components == 1;
  d->out_color_space = one ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(d);
  *size = cv::Size(static_cast<int>(d->output_width), static_cast<int>(d->output_height));
  *channels = d->output_components;
  return true;
}

bool jpegRows(jpeg_decompress_struct* d, JpegError* err, unsigned char* data, size_t step) {
  if (setjmp(err->jump)) return false;
  while (d->output_scanline < d->output_height) {
    JSAMPROW row = data + step * d->output_scanline;
    if (jpeg_read_scanlines(d, &row, 1) != 1) return false;
  }
  jpeg_finish_decompress(d);
  return true;
}

cv::Mat decodeJpeg(std::string_view bytes, bool gray, const PixelLimit& limit) {
  JpegReadGuard g;
  JpegError err;
  installJpegErrors(&err);
  g.d.err = &err.mgr;
  if (setjmp(err.jump)) return {};
  jpeg_create_decompress(&g.d);
  g.created = true;
  cv::Size size;
  int channels = 0;
  if (!jpegBegin(&g.d, &err, bytes, gray, limit, &size, &channels)) return {};
  cv::Mat image(size, CV_8UC(channels));
  if (!jpegRows(&g.d, &err, image.data, image.step)) return {};
  return image;
}

struct JpegWriteGuard {
  jpeg_compress_struct c{};
  bool created = false;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  ~JpegWriteGuard() {
    if (created) jpeg_destroy_compress(&c);
    std::free(buffer);
  }
};

bool jpegEncodeRows(JpegWriteGuard* g, JpegError* err, const unsigned char* data, size_t step,
                    cv::Size size, int channels, int quality) {
  if (setjmp(err->jump)) return false;
  jpeg_mem_dest(&g->c, &g->buffer, &g->size);
  g->c.image_width = static_cast<JDIMENSION>(size.width);
  g->c.image_height = static_cast<JDIMENSION>(size.height);
  g->c.input_components = channels;
  g->c.in_color_space = channels == 1 ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_set_defaults(&g->c);
  jpeg_set_quality(&g->c, quality, TRUE);
  jpeg_start_compress(&g->c, TRUE);
  while (g->c.next_scanline < g->c.image_height) {
    JSAMPROW row = const_cast<unsigned char*>(data + step * g->c.next_scanline);
    jpeg_write_scanlines(&g->c, &row, 1);
  }
  jpeg_finish_compress(&g->c);
  return true;
}

}  // namespace

cv::Mat decodeImage(std::string_view bytes, DecodeColor color, int64_t max_pixels,
                    cv::Size* refused) {
  const bool gray = color == DecodeColor::kGray;
  const PixelLimit limit{std::min(max_pixels, kMaxDecodePixels), refused};
  if (refused) *refused = cv::Size();
  if (startsWith(bytes, std::string_view("\x89PNG\r\n\x1a\n", 8)))
    return decodePng(bytes, gray, limit);
  if (startsWith(bytes, "\xFF\xD8")) return decodeJpeg(bytes, gray, limit);
  return {};
}

std::string encodePng(const cv::Mat& image, int compression) {
  const int depth = image.depth() == CV_8U ? 8 : image.depth() == CV_16U ? 16 : 0;
  const int channels = image.channels();
  if (image.empty() || depth == 0 || (channels != 1 && channels != 3 && channels != 4))
    throw std::invalid_argument(
        "encodePng: needs a non-empty 8- or 16-bit image with 1, 3 or 4 "
        "channels");
  PngWriteGuard g;
  g.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, pngError, pngWarning);
  if (g.png) g.info = png_create_info_struct(g.png);
  if (!g.info) throw std::runtime_error("encodePng: out of memory");
  std::string out;
  png_set_write_fn(g.png, &out, pngWrite, pngFlush);
  std::vector<png_bytep> rows = rowPointers(image);
  if (!pngEncodeRows(g.png, g.info, image.size(), depth, channels, std::clamp(compression, 0, 9),
                     rows.data()))
    throw std::runtime_error("encodePng: libpng failed");
  return out;
}

std::string encodeJpeg(const cv::Mat& image, int quality) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("encodeJpeg: needs a non-empty 8-bit image with 1 or 3 channels");
  const cv::Mat packed = image.isContinuous() ? image : image.clone();
  JpegWriteGuard g;
  JpegError err;
  installJpegErrors(&err);
  g.c.err = &err.mgr;
  if (setjmp(err.jump)) throw std::runtime_error("encodeJpeg: libjpeg failed");
  jpeg_create_compress(&g.c);
  g.created = true;
  if (!jpegEncodeRows(&g, &err, packed.data, packed.step, packed.size(), packed.channels(),
                      std::clamp(quality, 1, 100)))
    throw std::runtime_error("encodeJpeg: libjpeg failed");
  return std::string(reinterpret_cast<const char*>(g.buffer), g.size);
}

std::string encodeImage(std::string_view extension, const cv::Mat& image) {
  std::string ext(extension);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return encodePng(image);
  if (ext == ".jpg" || ext == ".jpeg") return encodeJpeg(image);
  throw std::invalid_argument("unsupported image extension '" + std::string(extension) +
                              "' (.png, .jpg or .jpeg)");
}

}  // namespace semloc
