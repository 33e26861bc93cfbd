// SPDX-License-Identifier: MIT
#pragma once
/// Thin RAII layer over the HDF5 C API: files, groups, attributes and 1-D/2-D datasets with a
/// `units` attribute, plus AtomicPath for write-to-temporary-then-rename output. Any HDF5 failure
/// throws dem::InputError naming the file and the object.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dem::h5 {

/// Owns an hid_t and closes it with the matching H5*close.
class Handle {
 public:
  enum class Kind { File, Group, Dataset, Dataspace, Attribute, Datatype, Plist };
  Handle() = default;
  Handle(hid_t id, Kind kind) : id_(id), kind_(kind) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), kind_(o.kind_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  [[nodiscard]] hid_t id() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }
  void close();

 private:
  hid_t id_ = -1;
  Kind kind_ = Kind::File;
};

[[nodiscard]] Handle create_file(const std::filesystem::path& path);  ///< truncates
/// Flushes a file being written; ResourceError (disk full, I/O error) instead of a silently truncated
/// file. Call it as the last step of a writer, before AtomicPath::commit().
void flush_file(const Handle& file, const std::filesystem::path& path);
[[nodiscard]] Handle open_file(const std::filesystem::path& path, bool writable = false);
[[nodiscard]] Handle create_group(hid_t loc, const std::string& name);
[[nodiscard]] Handle open_group(hid_t loc, const std::string& name);
[[nodiscard]] bool exists(hid_t loc, const std::string& name);  ///< link exists (one level)

void write_attr(hid_t loc, const std::string& name, double value);
void write_attr(hid_t loc, const std::string& name, std::int64_t value);
void write_attr(hid_t loc, const std::string& name, const std::string& value);
inline void write_attr(hid_t loc, const std::string& name, const char* value) {
  write_attr(loc, name, std::string(value));
}
inline void write_attr(hid_t loc, const std::string& name, int value) {
  write_attr(loc, name, static_cast<std::int64_t>(value));
}
[[nodiscard]] bool has_attr(hid_t loc, const std::string& name);
[[nodiscard]] double read_attr_double(hid_t loc, const std::string& name);
[[nodiscard]] std::int64_t read_attr_int(hid_t loc, const std::string& name);
[[nodiscard]] std::string read_attr_string(hid_t loc, const std::string& name);

/// 1-D float64 dataset with a `units` attribute (empty units = dimensionless, written as "1").
void write_vector(hid_t loc, const std::string& name, std::span<const double> v, std::string_view units);
/// 1-D int64 dataset.
void write_vector(hid_t loc, const std::string& name, std::span<const std::int64_t> v, std::string_view units);
/// Row-major rows x cols float64 dataset.
void write_matrix(hid_t loc, const std::string& name, std::span<const double> data, std::size_t rows,
                  std::size_t cols, std::string_view units);
/// Row-major rows x cols int64 dataset.
void write_matrix(hid_t loc, const std::string& name, std::span<const std::int64_t> data, std::size_t rows,
                  std::size_t cols, std::string_view units);
/// 1-D dataset of variable-length strings.
void write_strings(hid_t loc, const std::string& name, const std::vector<std::string>& v);

/// Extent of each dimension of a dataset (a path relative to `loc`, "/"-separated groups allowed).
[[nodiscard]] std::vector<std::size_t> dataset_shape(hid_t loc, const std::string& name);
/// Every dimension read flattened, row-major (an n x 2 dataset reads as 2n values).
[[nodiscard]] std::vector<double> read_vector(hid_t loc, const std::string& name);
[[nodiscard]] std::vector<std::int64_t> read_vector_int(hid_t loc, const std::string& name);
/// Row-major data plus (rows, cols).
[[nodiscard]] std::vector<double> read_matrix(hid_t loc, const std::string& name, std::size_t& rows,
                                              std::size_t& cols);
[[nodiscard]] std::vector<std::string> read_strings(hid_t loc, const std::string& name);

/// Removes the temporaries ".<file>.tmp-<pid>-<n>" in `dir` whose writer (pid) no longer exists
/// (killed by kill -9 or Ctrl-C). AtomicPath calls it once per folder and process, so every command
/// that writes into a folder cleans it.
void remove_stale_temporaries(const std::filesystem::path& dir);

/// Output written to a temporary sibling and renamed onto the target by commit(); if the object is
/// destroyed without commit() (exception, error) the temporary is removed, so no partial file is left.
/// The constructor checks that the target's folder exists and is writable (InputError otherwise).
class AtomicPath {
 public:
  explicit AtomicPath(std::filesystem::path target);
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;
  ~AtomicPath();
  [[nodiscard]] const std::filesystem::path& tmp() const { return tmp_; }
  [[nodiscard]] const std::filesystem::path& target() const { return target_; }
  void commit();

 private:
  std::filesystem::path target_, tmp_;
  bool committed_ = false;
};

}  // namespace dem::h5
