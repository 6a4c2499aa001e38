// Checked RAII wrapper over the HDF5 C API (hdf5.h).
#include "guideway/hdf5.h"

#include <fcntl.h>
#include <hdf5_hl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <mutex>

#include "guideway/errors.h"
#include "guideway/sha256.h"

namespace guideway::h5 {

void silence_library_errors() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Every file is closed by its owner (RAII, checked). The library's own atexit shutdown would
    // try again to flush a file whose close failed (disk full) and crash: switch it off.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
}

std::string library_error_text() {
  struct Walk {
    std::string innermost, minor;
  } walk;
  // Downward: the API call first, its innermost cause last; the innermost says what happened
  // ("file write failed: ... errno = 28, error message = 'No space left on device'").
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
        auto* w = static_cast<Walk*>(data);
        if (e->desc != nullptr && e->desc[0] != '\0') w->innermost = e->desc;
        char msg[256] = {};
        H5E_type_t type;
        if (H5Eget_msg(e->min_num, &type, msg, sizeof msg) > 0) w->minor = msg;
        return 0;
      },
      &walk);
  H5Eclear2(H5E_DEFAULT);
  std::string out = walk.innermost;
  // POSIX failures carry a long record ("file write failed: time = ..., errno = 28, error
  // message = 'No space left on device', ..."): keep what failed and the system's words.
  if (const auto at = out.find("error message = '"); at != std::string::npos) {
    const auto from = at + 17;
    const auto to = out.find('\'', from);
    const auto colon = out.find(':');
    out = (colon != std::string::npos && colon < at ? out.substr(0, colon) + ": " : std::string()) +
          out.substr(from, to == std::string::npos ? std::string::npos : to - from);
  }
  if (!walk.minor.empty() && out.find(walk.minor) == std::string::npos)
    out += out.empty() ? walk.minor : " (" + walk.minor + ")";
  std::replace(out.begin(), out.end(), '\n', ' ');
  return out;
}

void Handle::reset() {
  if (id_ >= 0 && closer_ != nullptr) closer_(id_);
  id_ = -1;
  closer_ = nullptr;
}

namespace {

// Owned helpers for transient HDF5 objects.
Handle own_space(hid_t id) { return Handle(id, H5Sclose); }
Handle own_type(hid_t id) { return Handle(id, H5Tclose); }
Handle own_plist(hid_t id) { return Handle(id, H5Pclose); }

Handle vlen_string_type() {
  Handle t = own_type(H5Tcopy(H5T_C_S1));
  if (!t.valid() || H5Tset_size(t.id(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(t.id(), H5T_CSET_UTF8) < 0)
    throw IoError("HDF5: cannot create the variable-length string type");
  return t;
}

Handle make_space(const std::vector<std::size_t>& dims) {
  if (dims.empty()) return own_space(H5Screate(H5S_SCALAR));
  std::vector<hsize_t> d(dims.begin(), dims.end());
  return own_space(H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr));
}

std::size_t element_count(const std::vector<std::size_t>& dims) {
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  return n;
}

Handle group_create_plist() {
  Handle p = own_plist(H5Pcreate(H5P_GROUP_CREATE));
  if (p.valid())
    H5Pset_link_creation_order(p.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  return p;
}

}  // namespace

void Node::fail(const std::string& what) const {
  std::string where = file_;
  if (!path_.empty() && path_ != "/") where += ": " + path_;
  const std::string cause = library_error_text();
  throw IoError(where + ": " + what + (cause.empty() ? "" : ": HDF5: " + cause));
}

std::string Node::child_path(const std::string& name) const {
  return (path_.empty() || path_ == "/") ? "/" + name : path_ + "/" + name;
}

// ---------------------------------------------------------------- attributes

void Node::set_attr(const std::string& name, const std::string& value) const {
  Handle type = vlen_string_type();
  Handle space = own_space(H5Screate(H5S_SCALAR));
  if (H5Aexists(id(), name.c_str()) > 0) H5Adelete(id(), name.c_str());
  Handle attr(H5Acreate2(id(), name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  const char* p = value.c_str();
  if (!attr.valid() || H5Awrite(attr.id(), type.id(), &p) < 0)
    fail("cannot write attribute '" + name + "'");
}

void Node::set_attr(const std::string& name, std::int64_t value) const {
  Handle space = own_space(H5Screate(H5S_SCALAR));
  if (H5Aexists(id(), name.c_str()) > 0) H5Adelete(id(), name.c_str());
  Handle attr(H5Acreate2(id(), name.c_str(), H5T_STD_I64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  if (!attr.valid() || H5Awrite(attr.id(), H5T_NATIVE_INT64, &value) < 0)
    fail("cannot write attribute '" + name + "'");
}

void Node::set_attr(const std::string& name, const std::vector<std::uint8_t>& values) const {
  Handle space = make_space({values.size()});
  if (H5Aexists(id(), name.c_str()) > 0) H5Adelete(id(), name.c_str());
  Handle attr(H5Acreate2(id(), name.c_str(), H5T_STD_U8LE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  if (!attr.valid() || H5Awrite(attr.id(), H5T_NATIVE_UINT8, values.data()) < 0)
    fail("cannot write attribute '" + name + "'");
}

bool Node::has_attr(const std::string& name) const {
  return H5Aexists(id(), name.c_str()) > 0;
}

std::string Node::attr_string(const std::string& name) const {
  Handle attr(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) fail("missing attribute '" + name + "'");
  Handle ftype = own_type(H5Aget_type(attr.id()));
  if (H5Tget_class(ftype.id()) != H5T_STRING) fail("attribute '" + name + "' is not a string");
  Handle space = own_space(H5Aget_space(attr.id()));
  if (H5Sget_simple_extent_npoints(space.id()) != 1)
    fail("attribute '" + name + "' is not a single string");
  if (H5Tis_variable_str(ftype.id()) > 0) {
    Handle mtype = vlen_string_type();
    char* p = nullptr;
    if (H5Aread(attr.id(), mtype.id(), &p) < 0) fail("cannot read attribute '" + name + "'");
    std::string out = p != nullptr ? p : "";
    H5free_memory(p);
    return out;
  }
  const std::size_t size = H5Tget_size(ftype.id());
  std::string buf(size, '\0');
  Handle mtype = own_type(H5Tcopy(H5T_C_S1));
  H5Tset_size(mtype.id(), size);
  if (H5Aread(attr.id(), mtype.id(), buf.data()) < 0) fail("cannot read attribute '" + name + "'");
  while (!buf.empty() && buf.back() == '\0') buf.pop_back();
  return buf;
}

std::int64_t Node::attr_int(const std::string& name) const {
  Handle attr(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) fail("missing attribute '" + name + "'");
  std::int64_t v = 0;
  if (H5Aread(attr.id(), H5T_NATIVE_INT64, &v) < 0) fail("cannot read attribute '" + name + "'");
  return v;
}

// ---------------------------------------------------------------- children

bool Node::has_child(const std::string& name) const {
  return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::string> Node::children() const {
  std::vector<std::string> names;
  H5G_info_t info;
  if (H5Gget_info(id(), &info) < 0) fail("cannot list members");
  // Creation order when the group tracks it (our files), else name order.
  H5_index_t index = H5_INDEX_CRT_ORDER;
  {
    char probe[1];
    if (info.nlinks > 0 &&
        H5Lget_name_by_idx(id(), ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, 0, probe, 1, H5P_DEFAULT) < 0)
      index = H5_INDEX_NAME;
  }
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(id(), ".", index, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail("cannot list members");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(id(), ".", index, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    names.push_back(std::move(name));
  }
  return names;
}

Node Node::create_group(const std::string& name) const {
  Handle gcpl = group_create_plist();
  Handle g(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail("cannot create group '" + name + "'");
  return Node(std::move(g), file_, child_path(name));
}

Node Node::open_group(const std::string& name) const {
  Handle g(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail("cannot open group '" + name + "'");
  return Node(std::move(g), file_, child_path(name));
}

Node Node::open_dataset(const std::string& name) const {
  Handle d(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail("cannot open dataset '" + name + "'");
  return Node(std::move(d), file_, child_path(name));
}

namespace {
// Chunks of at most ~1 MiB: the whole dataset when small, else the leading axes cut down.
std::vector<hsize_t> chunk_dims(const std::vector<std::size_t>& dims, std::size_t element_size) {
  constexpr std::size_t kChunkBytes = 1u << 20;
  std::vector<hsize_t> c(dims.begin(), dims.end());
  auto bytes = [&] {
    std::size_t n = element_size;
    for (auto d : c) n *= static_cast<std::size_t>(d);
    return n;
  };
  for (std::size_t axis = 0; axis < c.size() && bytes() > kChunkBytes; ++axis)
    while (c[axis] > 1 && bytes() > kChunkBytes) c[axis] = (c[axis] + 1) / 2;
  return c;
}
}  // namespace

Node Node::create_dataset(const std::string& name, const std::vector<std::size_t>& dims,
                          hid_t type, std::size_t element_size) const {
  Handle space = make_space(dims);
  if (!space.valid()) fail("cannot create dataspace for '" + name + "'");
  Handle dcpl = own_plist(H5Pcreate(H5P_DATASET_CREATE));
  if (!dcpl.valid()) fail("cannot create dataset properties for '" + name + "'");
  H5Pset_attr_creation_order(dcpl.id(), H5P_CRT_ORDER_TRACKED);
  // Fletcher-32 needs chunked storage, which needs a non-empty, non-scalar shape; HDF5 applies
  // no filter to variable-length strings (their digest alone covers them).
  const bool chunkable = H5Tis_variable_str(type) <= 0 && !dims.empty() && std::none_of(dims.begin(), dims.end(), [](std::size_t d) { return d == 0; });
  if (chunkable) {
    const std::vector<hsize_t> c = chunk_dims(dims, element_size);
    if (H5Pset_chunk(dcpl.id(), static_cast<int>(c.size()), c.data()) < 0 ||
        H5Pset_fletcher32(dcpl.id()) < 0)
      fail("cannot set up checksummed chunks for '" + name + "'");
  }
  Handle d(H5Dcreate2(id(), name.c_str(), type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
           H5Dclose);
  if (!d.valid()) fail("cannot create dataset '" + name + "'");
  return Node(std::move(d), file_, child_path(name));
}

void Node::write_all(hid_t type, const void* data, const char* what) const {
  if (H5Dwrite(id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(std::string("cannot write ") + what);
}

namespace {
static_assert(std::endian::native == std::endian::little,
              "digests hash the in-memory bytes of little-endian numbers");

template <class T>
std::string digest_of(const std::vector<T>& data) {
  return sha256_hex(std::string_view(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T)));
}

std::string digest_of_strings(const std::vector<std::string>& data) {
  Sha256 h;
  for (const auto& s : data) {
    h.update(s);
    h.update(std::string_view("\0", 1));
  }
  return h.hex_digest();
}
}  // namespace

void Node::check_digest(const std::string& digest) const {
  if (!has_attr(kDigestAttribute)) return;  // cubes of engines before the digests
  if (attr_string(kDigestAttribute) != digest)
    fail("damaged data: the values do not match their SHA-256 (guideway_sha256)");
}

template <class T>
Node Node::write_numbers(const std::string& name, const std::vector<std::size_t>& dims,
                         const std::vector<T>& data, hid_t file_type, hid_t memory_type,
                         const char* what) const {
  if (data.size() != element_count(dims)) fail("internal: size mismatch writing '" + name + "'");
  Node d = create_dataset(name, dims, file_type, sizeof(T));
  if (!data.empty()) d.write_all(memory_type, data.data(), what);
  d.set_attr(kDigestAttribute, digest_of(data));
  return d;
}

Node Node::write_doubles(const std::string& name, const std::vector<std::size_t>& dims,
                         const std::vector<double>& data) const {
  return write_numbers(name, dims, data, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, "float64 data");
}

Node Node::write_int64(const std::string& name, const std::vector<std::size_t>& dims,
                       const std::vector<std::int64_t>& data) const {
  return write_numbers(name, dims, data, H5T_STD_I64LE, H5T_NATIVE_INT64, "int64 data");
}

Node Node::write_uint8(const std::string& name, const std::vector<std::size_t>& dims,
                       const std::vector<std::uint8_t>& data) const {
  return write_numbers(name, dims, data, H5T_STD_U8LE, H5T_NATIVE_UINT8, "uint8 data");
}

Node Node::write_strings(const std::string& name, const std::vector<std::size_t>& dims,
                         const std::vector<std::string>& data) const {
  if (data.size() != element_count(dims)) fail("internal: size mismatch writing '" + name + "'");
  Handle type = vlen_string_type();
  Node d = create_dataset(name, dims, type.id(), sizeof(char*));
  std::vector<const char*> ptrs;
  ptrs.reserve(data.size());
  for (const auto& s : data) ptrs.push_back(s.c_str());
  if (!ptrs.empty()) d.write_all(type.id(), ptrs.data(), "string data");
  d.set_attr(kDigestAttribute, digest_of_strings(data));
  return d;
}

// ---------------------------------------------------------------- datasets

std::vector<std::size_t> Node::shape() const {
  Handle space = own_space(H5Dget_space(id()));
  if (!space.valid()) fail("cannot read dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) fail("cannot read dataspace");
  std::vector<hsize_t> d(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.id(), d.data(), nullptr);
  return {d.begin(), d.end()};
}

ElementKind Node::element_kind() const {
  Handle type = own_type(H5Dget_type(id()));
  switch (H5Tget_class(type.id())) {
    case H5T_FLOAT:
      return ElementKind::Float64;
    case H5T_INTEGER:
      return H5Tget_size(type.id()) == 1 ? ElementKind::UInt8 : ElementKind::Int64;
    case H5T_STRING:
      return ElementKind::String;
    default:
      return ElementKind::Other;
  }
}

namespace {
std::size_t npoints(const Node& d) { return element_count(d.shape()); }
}  // namespace

template <class T>
std::vector<T> Node::read_numbers(hid_t memory_type, const char* what) const {
  std::vector<T> out(npoints(*this));
  if (!out.empty() && H5Dread(id(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(std::string("cannot read ") + what);
  return out;
}

std::vector<double> Node::read_doubles() const {
  std::vector<double> out = read_numbers<double>(H5T_NATIVE_DOUBLE, "float64 data");
  if (has_attr(kDigestAttribute)) {
    // The digest covers the values as written (float64, or int64 for integer datasets).
    if (element_kind() == ElementKind::Float64) {
      check_digest(digest_of(out));
    } else {
      check_digest(digest_of(read_int64()));
    }
  }
  return out;
}

std::vector<std::int64_t> Node::read_int64() const {
  std::vector<std::int64_t> out = read_numbers<std::int64_t>(H5T_NATIVE_INT64, "integer data");
  check_digest(digest_of(out));
  return out;
}

std::vector<std::uint8_t> Node::read_uint8() const {
  std::vector<std::uint8_t> out = read_numbers<std::uint8_t>(H5T_NATIVE_UINT8, "uint8 data");
  check_digest(digest_of(out));
  return out;
}

std::vector<std::string> Node::read_strings() const {
  const std::size_t n = npoints(*this);
  std::vector<std::string> out;
  out.reserve(n);
  if (n == 0) return out;
  Handle ftype = own_type(H5Dget_type(id()));
  if (H5Tget_class(ftype.id()) != H5T_STRING) fail("dataset is not of strings");
  if (H5Tis_variable_str(ftype.id()) > 0) {
    Handle mtype = vlen_string_type();
    std::vector<char*> ptrs(n, nullptr);
    if (H5Dread(id(), mtype.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0) {
      for (char* p : ptrs) H5free_memory(p);  // whatever a failed read allocated (free(NULL) is fine)
      fail("cannot read string data");
    }
    for (char* p : ptrs) {
      out.emplace_back(p != nullptr ? p : "");
      H5free_memory(p);
    }
    check_digest(digest_of_strings(out));
    return out;
  }
  const std::size_t size = H5Tget_size(ftype.id());
  std::string buf(size * n, '\0');
  Handle mtype = own_type(H5Tcopy(H5T_C_S1));
  H5Tset_size(mtype.id(), size);
  if (H5Dread(id(), mtype.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    fail("cannot read string data");
  for (std::size_t i = 0; i < n; ++i) {
    std::string s = buf.substr(i * size, size);
    while (!s.empty() && s.back() == '\0') s.pop_back();
    out.push_back(std::move(s));
  }
  check_digest(digest_of_strings(out));
  return out;
}

void Node::make_scale(const std::string& dim_name) const {
  if (H5DSset_scale(id(), dim_name.c_str()) < 0) fail("cannot make dimension scale");
}

void Node::attach_scale(const Node& scale, unsigned axis) const {
  if (H5DSattach_scale(id(), scale.id(), axis) < 0)
    fail("cannot attach dimension scale " + scale.path());
}

// ---------------------------------------------------------------- files

namespace {
Handle strong_close_fapl() {
  Handle fapl = own_plist(H5Pcreate(H5P_FILE_ACCESS));
  if (fapl.valid()) H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_STRONG);
  return fapl;
}
}  // namespace

namespace {
constexpr char kSealMagic[] = "GUIDEWAY-CUBE 1\n";

std::string sha256_of_file_from(int fd, std::uint64_t from, std::uint64_t to, bool& ok) {
  Sha256 h;
  std::string buf(1u << 20, '\0');
  ok = true;
  for (std::uint64_t at = from; at < to;) {
    const auto want = static_cast<std::size_t>(std::min<std::uint64_t>(to - at, buf.size()));
    const ssize_t n = ::pread(fd, buf.data(), want, static_cast<off_t>(at));
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      ok = false;
      return "";
    }
    h.update(std::string_view(buf.data(), static_cast<std::size_t>(n)));
    at += static_cast<std::uint64_t>(n);
  }
  return h.hex_digest();
}
}  // namespace

Seal read_seal(const std::filesystem::path& path, bool verify) {
  Seal seal;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return seal;
  char block[kUserBlock] = {};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || ::pread(fd, block, sizeof block, 0) != static_cast<ssize_t>(sizeof block) ||
      std::memcmp(block, kSealMagic, sizeof kSealMagic - 1) != 0) {
    ::close(fd);
    return seal;
  }
  // "GUIDEWAY-CUBE 1\n" "job <name>\n" "size <bytes>\n" "sha256 <hex>\n", NUL padded.
  const std::string text(block, strnlen(block, sizeof block));
  auto field = [&](const std::string& key) -> std::string {
    const auto at = text.find("\n" + key + " ");
    if (at == std::string::npos) return "";
    const auto from = at + key.size() + 2;
    return text.substr(from, text.find('\n', from) - from);
  };
  const std::string size = field("size"), digest = field("sha256");
  seal.job_name = field("job");
  seal.present = !size.empty() && digest.size() == 64;
  if (seal.present && verify) {
    bool ok = false;
    seal.intact = size == std::to_string(st.st_size) &&
                  sha256_of_file_from(fd, kUserBlock, static_cast<std::uint64_t>(st.st_size), ok) == digest && ok;
  }
  ::close(fd);
  return seal;
}

void seal_file(const std::filesystem::path& path, const std::string& job_name) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw IoError(path.string() + ": cannot seal the file: " + std::strerror(errno));
  struct stat st {};
  bool ok = ::fstat(fd, &st) == 0;
  const std::string digest = ok ? sha256_of_file_from(fd, kUserBlock, static_cast<std::uint64_t>(st.st_size), ok) : "";
  std::string name = job_name;
  for (char& c : name)
    if (c == '\n' || c == '\0') c = ' ';
  std::string text = std::string(kSealMagic) + "job " + name.substr(0, 200) + "\nsize " +
                     std::to_string(st.st_size) + "\nsha256 " + digest + "\n";
  text.resize(kUserBlock, '\0');
  ok = ok && ::pwrite(fd, text.data(), text.size(), 0) == static_cast<ssize_t>(text.size()) && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok) throw IoError(path.string() + ": cannot seal the file: " + std::strerror(err));
}

Node create_file(const std::filesystem::path& path, bool with_user_block) {
  silence_library_errors();
  Handle fcpl = own_plist(H5Pcreate(H5P_FILE_CREATE));
  if (fcpl.valid())
    H5Pset_link_creation_order(fcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  if (fcpl.valid() && with_user_block) H5Pset_userblock(fcpl.id(), kUserBlock);
  Handle fapl = strong_close_fapl();
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_EXCL, fcpl.id(), fapl.id()), H5Fclose);
  if (!f.valid()) {
    const std::string cause = library_error_text();
    throw IoError(path.string() + ": cannot create HDF5 file" + (cause.empty() ? "" : ": HDF5: " + cause));
  }
  return Node(std::move(f), path.string(), "/");
}

Node open_file_read(const std::filesystem::path& path) {
  silence_library_errors();
  const Seal seal = read_seal(path, true);
  if (seal.present && !seal.intact)
    throw IoError(path.string() + ": damaged file: its bytes do not match the SHA-256 sealed in it "
                  "when it was written");
  Handle fapl = strong_close_fapl();
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.id()), H5Fclose);
  if (!f.valid()) {
    const std::string cause = library_error_text();
    throw IoError(path.string() + ": cannot open as an HDF5 file" + (cause.empty() ? "" : ": HDF5: " + cause));
  }
  if (!seal.present) {
    // A user block of our size without a seal: the seal itself was damaged.
    Handle fcpl(H5Fget_create_plist(f.id()), H5Pclose);
    hsize_t block = 0;
    if (fcpl.valid() && H5Pget_userblock(fcpl.id(), &block) >= 0 && block == kUserBlock)
      throw IoError(path.string() + ": damaged file: its integrity seal (the first 512 bytes) is damaged");
  }
  return Node(std::move(f), path.string(), "/");
}

namespace {
// Files whose H5Fclose failed: HDF5 1.10 crashes if they are closed a second time.
std::mutex g_failed_mutex;
std::vector<hid_t>& failed_closes() {
  static std::vector<hid_t> ids;
  return ids;
}
}  // namespace

void close_file(Node& file) {
  if (!file.handle_.valid()) return;
  const hid_t id = file.handle_.release();
  const bool flushed = H5Fflush(id, H5F_SCOPE_LOCAL) >= 0;
  std::string cause = flushed ? "" : library_error_text();
  const bool closed = H5Fclose(id) >= 0;
  if (!closed && cause.empty()) cause = library_error_text();
  if (!closed) {
    std::lock_guard lock(g_failed_mutex);
    failed_closes().push_back(id);
  }
  if (!flushed || !closed) {
    close_all_open_objects();
    throw IoError(file.file() + ": cannot write the file" + (cause.empty() ? "" : ": HDF5: " + cause));
  }
}

std::size_t close_all_open_objects() {
  const ssize_t n = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (n <= 0) return 0;
  std::vector<hid_t> ids(static_cast<std::size_t>(n));
  const ssize_t got = H5Fget_obj_ids(H5F_OBJ_ALL, H5F_OBJ_ALL, ids.size(), ids.data());
  for (ssize_t i = 0; i < got; ++i) {
    const hid_t id = ids[static_cast<std::size_t>(i)];
    bool failed = false;
    {
      std::lock_guard lock(g_failed_mutex);
      failed = std::find(failed_closes().begin(), failed_closes().end(), id) != failed_closes().end();
    }
    switch (H5Iget_type(id)) {
      case H5I_FILE:
        if (!failed && H5Fclose(id) < 0) {
          std::lock_guard lock(g_failed_mutex);
          failed_closes().push_back(id);
        }
        break;
      case H5I_GROUP: H5Gclose(id); break;
      case H5I_DATASET: H5Dclose(id); break;
      case H5I_ATTR: H5Aclose(id); break;
      case H5I_DATATYPE: H5Tclose(id); break;
      default: break;
    }
  }
  H5Eclear2(H5E_DEFAULT);
  return static_cast<std::size_t>(got);
}

}  // namespace guideway::h5
