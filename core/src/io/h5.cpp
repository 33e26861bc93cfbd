// SPDX-License-Identifier: MIT
#include "dem/io/h5.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <mutex>
#include <set>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "dem/error.hpp"

namespace dem::h5 {
namespace {

struct SilenceHdf5 {
  SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceHdf5 kSilence;  // HDF5 failures become exceptions, not stack dumps on stderr.

std::string object_name(hid_t loc, const std::string& name) {
  char buf[1024] = {0};
  ssize_t n = H5Iget_name(loc, buf, sizeof(buf));
  char fbuf[1024] = {0};
  H5Fget_name(loc, fbuf, sizeof(fbuf));
  std::string path = n > 0 ? std::string(buf) : std::string("?");
  if (path != "/") path += "/";
  return std::string(fbuf) + ":" + path + name;
}

// Reading is about the input (a missing or malformed file: exit 2); a failed create or write is the
// machine's (disk full, quota, I/O error: exit 1).
[[noreturn]] void fail(hid_t loc, const std::string& name, const char* what) {
  const std::string msg = "HDF5: " + std::string(what) + " " + object_name(loc, name);
  const std::string_view w(what);
  if (w.starts_with("cannot create") || w.starts_with("cannot write"))
    throw ResourceError(msg + " (disk full or not writable?)");
  throw InputError(msg);
}

hid_t check(hid_t id, hid_t loc, const std::string& name, const char* what) {
  if (id < 0) fail(loc, name, what);
  return id;
}

void check(herr_t status, hid_t loc, const std::string& name, const char* what, int) {
  if (status < 0) fail(loc, name, what);
}

Handle scalar_space() { return {H5Screate(H5S_SCALAR), Handle::Kind::Dataspace}; }

Handle string_type() {
  Handle t{H5Tcopy(H5T_C_S1), Handle::Kind::Datatype};
  H5Tset_size(t.id(), H5T_VARIABLE);
  H5Tset_cset(t.id(), H5T_CSET_UTF8);
  return t;
}

Handle open_attr(hid_t loc, const std::string& name) {
  return {check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), loc, name, "cannot open attribute"),
          Handle::Kind::Attribute};
}

// A scalar attribute of the expected type class: H5Aread writes every element of the attribute, so
// a 3-element attribute read into one double would overwrite the stack (found by fuzz_readers).
Handle open_scalar_attr(hid_t loc, const std::string& name, H5T_class_t expected) {
  Handle a = open_attr(loc, name);
  Handle space{H5Aget_space(a.id()), Handle::Kind::Dataspace};
  if (space.id() < 0 || H5Sget_simple_extent_npoints(space.id()) != 1) fail(loc, name, "expected a single-valued attribute");
  Handle type{H5Aget_type(a.id()), Handle::Kind::Datatype};
  const H5T_class_t cls = type.id() < 0 ? H5T_NO_CLASS : H5Tget_class(type.id());
  const bool numeric = cls == H5T_INTEGER || cls == H5T_FLOAT;
  if (expected == H5T_STRING ? cls != H5T_STRING : !numeric) fail(loc, name, expected == H5T_STRING ? "expected a string attribute" : "expected a numeric attribute");
  return a;
}

void write_attr_raw(hid_t loc, const std::string& name, hid_t type, const void* data) {
  if (H5Aexists(loc, name.c_str()) > 0) H5Adelete(loc, name.c_str());
  Handle space = scalar_space();
  Handle a{check(H5Acreate2(loc, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), loc, name,
                 "cannot create attribute"),
           Handle::Kind::Attribute};
  check(H5Awrite(a.id(), type, data), loc, name, "cannot write attribute", 0);
}

void write_nd(hid_t loc, const std::string& name, hid_t type, const void* data, int rank, const hsize_t* dims,
              std::string_view units) {
  Handle space{H5Screate_simple(rank, dims, nullptr), Handle::Kind::Dataspace};
  Handle d{check(H5Dcreate2(loc, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), loc,
                 name, "cannot create dataset"),
           Handle::Kind::Dataset};
  hsize_t total = 1;
  for (int k = 0; k < rank; ++k) total *= dims[k];
  if (total > 0) check(H5Dwrite(d.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), loc, name, "cannot write", 0);
  write_attr(d.id(), "units", units.empty() ? std::string("1") : std::string(units));
}

Handle open_dataset(hid_t loc, const std::string& name, std::vector<hsize_t>& dims) {
  Handle d{check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), loc, name, "cannot open dataset"),
           Handle::Kind::Dataset};
  Handle space{H5Dget_space(d.id()), Handle::Kind::Dataspace};
  const int rank = H5Sget_simple_extent_ndims(space.id());
  dims.assign(static_cast<std::size_t>(rank < 0 ? 0 : rank), 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  return d;
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    close();
    id_ = o.id_;
    kind_ = o.kind_;
    o.id_ = -1;
  }
  return *this;
}

Handle::~Handle() { close(); }

void Handle::close() {
  if (id_ < 0) return;
  switch (kind_) {
    case Kind::File: H5Fclose(id_); break;
    case Kind::Group: H5Gclose(id_); break;
    case Kind::Dataset: H5Dclose(id_); break;
    case Kind::Dataspace: H5Sclose(id_); break;
    case Kind::Attribute: H5Aclose(id_); break;
    case Kind::Datatype: H5Tclose(id_); break;
    case Kind::Plist: H5Pclose(id_); break;
  }
  id_ = -1;
}

Handle create_file(const std::filesystem::path& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the error stack is per thread (thread-safe HDF5)
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  // The folder was checked by AtomicPath: a failure here is the disk's (full, quota, I/O error).
  if (id < 0) throw ResourceError(path.string() + ": cannot create HDF5 file (disk full or folder not writable?)");
  return {id, Handle::Kind::File};
}

void flush_file(const Handle& file, const std::filesystem::path& path) {
  if (H5Fflush(file.id(), H5F_SCOPE_LOCAL) < 0)
    throw ResourceError(path.string() + ": cannot write HDF5 file to disk (disk full or I/O error?)");
}

Handle open_file(const std::filesystem::path& path, bool writable) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the error stack is per thread (thread-safe HDF5)
  const hid_t id = H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError(path.string() + ": cannot open HDF5 file (missing or not HDF5)");
  return {id, Handle::Kind::File};
}

Handle create_group(hid_t loc, const std::string& name) {
  return {check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), loc, name,
                "cannot create group"),
          Handle::Kind::Group};
}

Handle open_group(hid_t loc, const std::string& name) {
  return {check(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), loc, name, "cannot open group"), Handle::Kind::Group};
}

bool exists(hid_t loc, const std::string& name) { return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0; }

void write_attr(hid_t loc, const std::string& name, double value) {
  write_attr_raw(loc, name, H5T_NATIVE_DOUBLE, &value);
}
void write_attr(hid_t loc, const std::string& name, std::int64_t value) {
  write_attr_raw(loc, name, H5T_NATIVE_INT64, &value);
}
void write_attr(hid_t loc, const std::string& name, const std::string& value) {
  Handle t = string_type();
  const char* p = value.c_str();
  write_attr_raw(loc, name, t.id(), &p);
}

bool has_attr(hid_t loc, const std::string& name) { return H5Aexists(loc, name.c_str()) > 0; }

double read_attr_double(hid_t loc, const std::string& name) {
  Handle a = open_scalar_attr(loc, name, H5T_FLOAT);
  double v = 0;
  check(H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v), loc, name, "cannot read attribute", 0);
  return v;
}

std::int64_t read_attr_int(hid_t loc, const std::string& name) {
  Handle a = open_scalar_attr(loc, name, H5T_INTEGER);
  std::int64_t v = 0;
  check(H5Aread(a.id(), H5T_NATIVE_INT64, &v), loc, name, "cannot read attribute", 0);
  return v;
}

std::string read_attr_string(hid_t loc, const std::string& name) {
  Handle a = open_scalar_attr(loc, name, H5T_STRING);
  Handle t = string_type();
  char* p = nullptr;
  check(H5Aread(a.id(), t.id(), &p), loc, name, "cannot read attribute", 0);
  std::string s = p ? p : "";
  if (p) H5free_memory(p);
  return s;
}

void write_vector(hid_t loc, const std::string& name, std::span<const double> v, std::string_view units) {
  const hsize_t dims[1] = {v.size()};
  write_nd(loc, name, H5T_NATIVE_DOUBLE, v.data(), 1, dims, units);
}

void write_vector(hid_t loc, const std::string& name, std::span<const std::int64_t> v, std::string_view units) {
  const hsize_t dims[1] = {v.size()};
  write_nd(loc, name, H5T_NATIVE_INT64, v.data(), 1, dims, units);
}

void write_matrix(hid_t loc, const std::string& name, std::span<const double> data, std::size_t rows,
                  std::size_t cols, std::string_view units) {
  if (data.size() != rows * cols) fail(loc, name, "matrix size mismatch for");
  const hsize_t dims[2] = {rows, cols};
  write_nd(loc, name, H5T_NATIVE_DOUBLE, data.data(), 2, dims, units);
}

void write_matrix(hid_t loc, const std::string& name, std::span<const std::int64_t> data, std::size_t rows,
                  std::size_t cols, std::string_view units) {
  if (data.size() != rows * cols) fail(loc, name, "matrix size mismatch for");
  const hsize_t dims[2] = {rows, cols};
  write_nd(loc, name, H5T_NATIVE_INT64, data.data(), 2, dims, units);
}

std::vector<std::size_t> dataset_shape(hid_t loc, const std::string& name) {
  std::vector<hsize_t> dims;
  Handle d = open_dataset(loc, name, dims);
  return {dims.begin(), dims.end()};
}

void write_strings(hid_t loc, const std::string& name, const std::vector<std::string>& v) {
  std::vector<const char*> ptrs;
  ptrs.reserve(v.size());
  for (const auto& s : v) ptrs.push_back(s.c_str());
  Handle t = string_type();
  const hsize_t dims[1] = {v.size()};
  write_nd(loc, name, t.id(), ptrs.data(), 1, dims, "");
}

std::vector<double> read_vector(hid_t loc, const std::string& name) {
  std::vector<hsize_t> dims;
  Handle d = open_dataset(loc, name, dims);
  hsize_t total = 1;
  for (auto x : dims) total *= x;
  std::vector<double> v(total);
  if (total > 0) check(H5Dread(d.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), loc, name,
                       "cannot read", 0);
  return v;
}

std::vector<std::int64_t> read_vector_int(hid_t loc, const std::string& name) {
  std::vector<hsize_t> dims;
  Handle d = open_dataset(loc, name, dims);
  hsize_t total = 1;
  for (auto x : dims) total *= x;
  std::vector<std::int64_t> v(total);
  if (total > 0) check(H5Dread(d.id(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), loc, name,
                       "cannot read", 0);
  return v;
}

std::vector<double> read_matrix(hid_t loc, const std::string& name, std::size_t& rows, std::size_t& cols) {
  std::vector<hsize_t> dims;
  { Handle d = open_dataset(loc, name, dims); }
  if (dims.size() != 2) fail(loc, name, "expected a 2-D dataset:");
  rows = dims[0];
  cols = dims[1];
  return read_vector(loc, name);
}

std::vector<std::string> read_strings(hid_t loc, const std::string& name) {
  std::vector<hsize_t> dims;
  Handle d = open_dataset(loc, name, dims);
  hsize_t n = dims.empty() ? 0 : 1;  // every element: a 2-D string dataset would overrun a dims[0] buffer
  for (auto x : dims) n *= x;
  std::vector<char*> ptrs(n, nullptr);
  Handle t = string_type();
  if (n > 0) check(H5Dread(d.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), loc, name, "cannot read", 0);
  std::vector<std::string> out;
  for (char* p : ptrs) {
    out.emplace_back(p ? p : "");
    if (p) H5free_memory(p);
  }
  return out;
}

void remove_stale_temporaries(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir.empty() ? "." : dir, ec)) {
    const std::string name = e.path().filename().string();
    const auto at = name.rfind(".tmp-");
    if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + at + 5, &end, 10);
    if (pid <= 0 || end == nullptr || *end != '-') continue;  // not ".<file>.tmp-<pid>-<n>"
    if (pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) std::filesystem::remove(e.path(), ec);
  }
}

AtomicPath::AtomicPath(std::filesystem::path target) : target_(std::move(target)) {
  static std::atomic<unsigned> counter{0};
  const auto dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(target_.string() + ": output folder '" + dir.string() + "' does not exist");
  if (std::filesystem::is_directory(target_, ec))
    throw InputError(target_.string() + ": output path is a folder");
  {
    // Once per folder and process: the temporaries of writers that were killed (their pid is gone).
    static std::mutex mutex;
    static std::set<std::filesystem::path> cleaned;
    const std::lock_guard lock(mutex);
    if (cleaned.insert(std::filesystem::absolute(dir, ec)).second) remove_stale_temporaries(dir);
  }
  // Host, process and counter: unique even when ranks on several hosts of a shared filesystem
  // write the same file (the last rename wins; each writer's file is complete).
  char host[64] = {};
  if (::gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  tmp_ = dir / ("." + target_.filename().string() + ".tmp-" + std::string(host) + "-" + std::to_string(::getpid()) +
                "-" + std::to_string(counter++));
  {
    std::ofstream probe(tmp_);
    if (!probe) throw InputError(target_.string() + ": output folder '" + dir.string() + "' is not writable");
  }
  std::filesystem::remove(tmp_, ec);
}

AtomicPath::~AtomicPath() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicPath::commit() {
  std::error_code ec;
  std::filesystem::rename(tmp_, target_, ec);
  if (ec) throw ResourceError(target_.string() + ": cannot move finished output into place: " + ec.message());
  committed_ = true;
}

}  // namespace dem::h5
