// SPDX-License-Identifier: MIT
// PNG encoding through cairo (cairo_surface_write_to_png_stream), into a temporary sibling that is
// renamed over the target.
#include <cairo.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>

#include "dem/error.hpp"
#include "dem/plot/chart.hpp"

namespace dem::plot {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& why) {
  throw InputError(path.string() + ": cannot write PNG: " + why);
}

/// A uniquely named, newly created hidden sibling of `path` ("dir/.name.XXXXXX"), opened for
/// writing.
struct TempFile {
  std::string name;
  std::FILE* file = nullptr;
  explicit TempFile(const std::filesystem::path& path) {
    std::string hidden(".");  // appended, not "." + s: GCC 12 warns falsely (-Wrestrict) on that
    hidden += path.filename().string();
    hidden += ".XXXXXX";
    name = (path.parent_path() / hidden).string();
    const int fd = ::mkstemp(name.data());
    if (fd < 0) fail(path, std::strerror(errno));
    ::fchmod(fd, 0644);  // mkstemp creates 0600; a report image is meant to be shared
    file = ::fdopen(fd, "wb");
    if (file == nullptr) {
      const int err = errno;
      ::close(fd);
      std::remove(name.c_str());
      fail(path, std::strerror(err));
    }
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  /// Closes the file; true when every byte reached the OS.
  bool close() {
    const bool ok = std::fflush(file) == 0 && std::ferror(file) == 0;
    const bool closed = std::fclose(file) == 0;
    file = nullptr;
    return ok && closed;
  }
  ~TempFile() {
    if (file != nullptr) std::fclose(file);
    if (!name.empty()) std::remove(name.c_str());
  }
};

}  // namespace

void write_png(const Image& image, const std::filesystem::path& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3) {
    fail(path, "image of " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                   " px holds " + std::to_string(image.rgb.size()) + " bytes");
  }
  if (path.filename().empty()) fail(path, "no file name");
  TempFile tmp(path);
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface));
    cairo_surface_destroy(surface);
    fail(path, "cairo: " + why);
  }
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  std::size_t k = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x, k += 3) {
      const std::uint32_t v = (std::uint32_t{image.rgb[k]} << 16) |
                              (std::uint32_t{image.rgb[k + 1]} << 8) | image.rgb[k + 2];
      std::memcpy(data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, &v, 4);
    }
  }
  cairo_surface_mark_dirty(surface);
  const cairo_status_t written = cairo_surface_write_to_png_stream(
      surface,
      [](void* closure, const unsigned char* bytes, unsigned int length) {
        return std::fwrite(bytes, 1, length, static_cast<std::FILE*>(closure)) == length
                   ? CAIRO_STATUS_SUCCESS
                   : CAIRO_STATUS_WRITE_ERROR;
      },
      tmp.file);
  cairo_surface_destroy(surface);
  if (written != CAIRO_STATUS_SUCCESS) {
    fail(path, written == CAIRO_STATUS_WRITE_ERROR ? std::strerror(errno)
                                                   : cairo_status_to_string(written));
  }
  if (!tmp.close()) fail(path, std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(tmp.name, path, ec);
  if (ec) fail(path, ec.message());
  tmp.name.clear();  // renamed: nothing to remove
}

}  // namespace dem::plot
