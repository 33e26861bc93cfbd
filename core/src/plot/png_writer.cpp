// SPDX-License-Identifier: MIT
// PNG encoding through libpng's simplified API (png_image_*), which reports errors as a return
// value and message, so no setjmp/longjmp crosses C++ frames here.
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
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
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  const int encoded = png_image_write_to_stdio(&png, tmp.file, 0, image.rgb.data(), 0, nullptr);
  const std::string message = png.message;
  png_image_free(&png);
  if (encoded == 0) fail(path, "libpng: " + message);
  if (!tmp.close()) fail(path, std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(tmp.name, path, ec);
  if (ec) fail(path, ec.message());
  tmp.name.clear();  // renamed: nothing to remove
}

}  // namespace dem::plot
