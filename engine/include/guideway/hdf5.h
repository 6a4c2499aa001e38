// One checked RAII wrapper around every HDF5 C call the engine makes (conventions.md: "every HDF5
// call goes through one checked wrapper", after HighFive's h5*_wrapper).
//
// Every handle closes itself; every failing call throws guideway::IoError naming the file, the
// object path and what failed ("results/a.h5: /Ym: cannot write dataset"). HDF5's automatic error
// stack printing is switched off the first time a file is opened, so users see one line, not the
// library's backtrace. The HDF5 library serialises all calls: only one thread (the writer) uses
// these objects at a time.
//
// Strings are written as variable-length UTF-8 (vlen) so that h5py returns `str` and netCDF-4
// readers (h5netcdf, ncdump) see NC_STRING. Groups track link creation order, which netCDF-4
// expects of the files it reads.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace guideway::h5 {

// Switches off HDF5's automatic error printing (idempotent, thread-compatible).
void silence_library_errors();

// The library's current error stack walked into one line (its innermost cause first, e.g.
// "file write failed (No space left on device)"), then cleared; "" when the stack is empty.
std::string library_error_text();

// Integrity (docs/cube-format.md "Integrity"): every dataset the engine writes carries
// `guideway_sha256`, the SHA-256 of its values in a canonical byte form (numbers: little-endian
// IEEE/two's complement of the file type; strings: each string's UTF-8 bytes and a NUL), and
// chunked datasets also HDF5's Fletcher-32 filter. Reads verify both: damage is an IoError naming
// the file and the dataset, never data.
inline constexpr const char* kDigestAttribute = "guideway_sha256";

// A move-only owned hid_t with its close function.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept { swap(other); }
  Handle& operator=(Handle&& other) noexcept {
    Handle tmp(std::move(other));
    swap(tmp);
    return *this;
  }
  ~Handle() { reset(); }
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();
  // Gives up ownership without closing (the caller closes, checked).
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    closer_ = nullptr;
    return id;
  }

 private:
  void swap(Handle& other) noexcept {
    std::swap(id_, other.id_);
    std::swap(closer_, other.closer_);
  }
  hid_t id_ = -1;
  herr_t (*closer_)(hid_t) = nullptr;
};

// What kind of element a dataset holds.
enum class ElementKind { Float64, Int64, UInt8, String, Other };

// A file, group or dataset, with the file name and object path used in error messages.
class Node {
 public:
  Node() = default;
  Node(Handle handle, std::string file, std::string path)
      : handle_(std::move(handle)), file_(std::move(file)), path_(std::move(path)) {}
  hid_t id() const { return handle_.id(); }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const;  // appends library_error_text()
  friend void close_file(Node& file);

  // --- attributes (on any node) ---
  void set_attr(const std::string& name, const std::string& value) const;  // scalar vlen string
  void set_attr(const std::string& name, std::int64_t value) const;       // scalar int64
  void set_attr(const std::string& name, const std::vector<std::uint8_t>& values) const;
  bool has_attr(const std::string& name) const;
  std::string attr_string(const std::string& name) const;    // vlen or fixed-length string
  std::int64_t attr_int(const std::string& name) const;

  // --- children (on files and groups) ---
  bool has_child(const std::string& name) const;
  std::vector<std::string> children() const;  // names of links in creation/name order
  Node create_group(const std::string& name) const;
  Node open_group(const std::string& name) const;
  Node open_dataset(const std::string& name) const;
  // Datasets of shape `dims` (empty dims = scalar dataspace), data in C order.
  Node write_doubles(const std::string& name, const std::vector<std::size_t>& dims,
                     const std::vector<double>& data) const;
  Node write_int64(const std::string& name, const std::vector<std::size_t>& dims,
                   const std::vector<std::int64_t>& data) const;
  Node write_uint8(const std::string& name, const std::vector<std::size_t>& dims,
                   const std::vector<std::uint8_t>& data) const;
  Node write_strings(const std::string& name, const std::vector<std::size_t>& dims,
                     const std::vector<std::string>& data) const;

  // --- datasets ---
  std::vector<std::size_t> shape() const;
  ElementKind element_kind() const;
  std::vector<double> read_doubles() const;
  std::vector<std::int64_t> read_int64() const;
  std::vector<std::uint8_t> read_uint8() const;
  std::vector<std::string> read_strings() const;
  // True when the dataset carries a digest (written by this engine version or later).
  bool has_digest() const { return has_attr(kDigestAttribute); }
  // Dimension scales (H5DS): make this dataset the scale `dim_name`; attach `scale` to axis `axis`.
  void make_scale(const std::string& dim_name) const;
  void attach_scale(const Node& scale, unsigned axis) const;

 private:
  Node create_dataset(const std::string& name, const std::vector<std::size_t>& dims,
                      hid_t type, std::size_t element_size) const;
  void write_all(hid_t type, const void* data, const char* what) const;
  // The numeric datasets (float64, int64, uint8): written with their digest; read as stored.
  template <class T>
  Node write_numbers(const std::string& name, const std::vector<std::size_t>& dims,
                     const std::vector<T>& data, hid_t file_type, hid_t memory_type,
                     const char* what) const;
  template <class T>
  std::vector<T> read_numbers(hid_t memory_type, const char* what) const;
  void check_digest(const std::string& digest) const;
  std::string child_path(const std::string& name) const;

  Handle handle_;
  std::string file_;
  std::string path_;
};

// Whole-file seal (docs/cube-format.md "Integrity"): cubes are created with a 512-byte HDF5 user
// block, which the library and every HDF5 reader skip. After the file is closed, `seal_file`
// writes into it "GUIDEWAY-CUBE 1", the job name, the file size and the SHA-256 of every byte
// after the block. `open_file_read` checks a sealed file before the HDF5 library parses any of
// it, so a damaged cube is refused with its path (the library itself can crash or loop on
// damaged structures). A file with a user block but no valid seal is refused as damaged.
inline constexpr std::size_t kUserBlock = 512;
struct Seal {
  bool present = false;  // the block holds a well-formed seal
  std::string job_name;
  bool intact = false;   // and the bytes after it match
};
Seal read_seal(const std::filesystem::path& path, bool verify);
void seal_file(const std::filesystem::path& path, const std::string& job_name);

// A new file (the path must not exist: H5F_ACC_EXCL, so a planted file or symbolic link is never
// written through), or an existing file opened read-only. Files close with H5F_CLOSE_STRONG.
Node create_file(const std::filesystem::path& path, bool with_user_block = true);
Node open_file_read(const std::filesystem::path& path);
// Flushes and closes a file node, checking both (disk full is reported here, not lost in a
// destructor). Afterwards the node is empty.
void close_file(Node& file);
// Closes every object the library still has open (after a failure), so nothing is left for the
// library's atexit handler to flush. Returns how many were open.
std::size_t close_all_open_objects();

}  // namespace guideway::h5
