// The HDF5 campaign store's writer and reader as a plugin, kosmodyn_hdf5.so (sim/plugin_abi.hpp;
// the file layout is described in sim/campaign_hdf5.hpp, docs/montecarlo.md "HDF5 store").
// Opened by sim::write_campaign_hdf5, read_campaign_hdf5 and hdf5_dataset_layout on first use,
// so that no other kosmodyn process maps HDF5. It links no part of kosmodyn_core: the host
// hands over the columns and series it made (campaign_columns, campaign_series) and the
// temporary file's name; the structs are the header's plain data, built with the same tree.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include <hdf5.h>

#include "kosmodyn/sim/campaign_hdf5.hpp"
#include "kosmodyn/sim/plugin_abi.hpp"
#include "kosmodyn/version.hpp"
#include "plugin_guard.hpp"

namespace kosmodyn::plugin_hdf5 {

using namespace kosmodyn::sim;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using plugin::HostError;

}  // namespace


namespace {

// One HDF5 identifier, closed by its own function when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5: " + what + " failed");
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

// HDF5 prints its error stack to stderr by default; we report one line instead.
void quiet_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// A link name cannot hold '/' (it would make groups) nor be "."; the original name is kept in
// the dataset's "name" attribute.
std::string link_name(const std::string& name) {
  std::string s = name;
  std::replace(s.begin(), s.end(), '/', '|');
  if (s.empty() || s == ".") s = "_" + s;
  return s;
}

hid_t string_type() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

// h5py's bool: an enum FALSE = 0, TRUE = 1 on a signed char; numpy reads it as bool.
hid_t bool_type() {
  const hid_t t = H5Tenum_create(H5T_NATIVE_INT8);
  const signed char f = 0, tr = 1;
  H5Tenum_insert(t, "FALSE", &f);
  H5Tenum_insert(t, "TRUE", &tr);
  return t;
}

// File access without HDF5's flock-based file locking, which fails on some cluster file systems
// (NFS, Lustre) and is not needed here: a writer owns its temporary file, readers see only
// complete, renamed files.
hid_t file_access() {
  const hid_t p = H5Pcreate(H5P_FILE_ACCESS);
#if H5_VERSION_GE(1, 10, 7)
  H5Pset_file_locking(p, 0, 1);
#endif
  return p;
}

// Property lists without modification times, so that the same rows give the same bytes.
hid_t group_plist() {
  const hid_t p = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(p, 0);
  return p;
}

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  Handle type(string_type(), H5Tclose, "string type");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute " + name);
  const char* p = value.c_str();
  check(H5Awrite(attr, type, &p), "writing attribute " + name);
}

void write_json_attribute(hid_t obj, const std::string& name, const json& v) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  if (v.is_string()) return write_string_attribute(obj, name, v.get<std::string>());
  if (v.is_number_integer()) {
    const std::int64_t x = v.get<std::int64_t>();
    Handle attr(H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute " + name);
    check(H5Awrite(attr, H5T_NATIVE_INT64, &x), "writing attribute " + name);
    return;
  }
  if (v.is_number()) {
    const double x = v.get<double>();
    Handle attr(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute " + name);
    check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &x), "writing attribute " + name);
    return;
  }
  write_string_attribute(obj, name, v.dump());  // objects, arrays, booleans: JSON text
}

struct Writer {
  hid_t file;
  const Hdf5StoreOptions& opt;
  void* progress_ctx;
  kosmodyn_hdf5_progress after_dataset;  ///< the host's Hdf5StoreOptions::after_dataset

  // A dataset creation property list: chunked, optionally shuffle + deflate, NaN fill, no times.
  hid_t dcpl(int rank, const hsize_t* chunk, bool compress, bool nan_fill) const {
    const hid_t p = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_obj_track_times(p, 0);
    H5Pset_chunk(p, rank, chunk);
    if (compress) {
      H5Pset_shuffle(p);  // bytes of equal significance together: doubles compress far better
      H5Pset_deflate(p, static_cast<unsigned>(opt.deflate_level));
    }
    if (nan_fill) H5Pset_fill_value(p, H5T_NATIVE_DOUBLE, &kNaN);
    return p;
  }

  hsize_t table_chunk(std::size_t n) const { return static_cast<hsize_t>(std::max<std::size_t>(1, std::min(n, opt.table_chunk_rows))); }

  void column(hid_t group, const std::string& name, hid_t file_type, hid_t mem_type, const void* data, std::size_t n,
              bool compress) const {
    const hsize_t dims[1] = {static_cast<hsize_t>(n)}, chunk[1] = {table_chunk(n)};
    Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, "dataspace of " + name);
    Handle p(dcpl(1, chunk, compress, false), H5Pclose, "creation list of " + name);
    const std::string link = link_name(name);
    Handle d(H5Dcreate2(group, link.c_str(), file_type, space, H5P_DEFAULT, p, H5P_DEFAULT), H5Dclose, "creating " + name);
    if (n) check(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + name);
    if (link != name) write_string_attribute(d, "name", name);
    progress(group, link);
  }

  void progress(hid_t group, const std::string& link) const {
    char path[1024] = "";
    H5Iget_name(group, path, sizeof path);
    if (after_dataset(progress_ctx, (std::string(path) + "/" + link).c_str()) != 0) throw HostError();
  }

  void doubles(hid_t group, const std::string& name, const std::vector<double>& v) const {
    column(group, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size(), true);
  }

  void strings(hid_t group, const std::string& name, const std::vector<std::string>& v) const {
    std::vector<const char*> p;
    p.reserve(v.size());
    for (const auto& s : v) p.push_back(s.c_str());
    Handle t(string_type(), H5Tclose, "string type");
    column(group, name, t, t, p.data(), v.size(), false);  // variable-length: the filters would see heap ids only
  }

  void series(hid_t group, const CampaignSeries::Signal& s, std::size_t runs, std::size_t G) const {
    // Chunks of whole runs about chunk_bytes large (a run's series is what one reads together);
    // a series longer than a chunk is cut along the grid.
    const std::size_t per_run = std::max<std::size_t>(1, G) * sizeof(double);
    const std::size_t rows = std::clamp<std::size_t>(opt.chunk_bytes / per_run, 1, std::max<std::size_t>(1, runs));
    const std::size_t cols = rows > 1 ? G : std::clamp<std::size_t>(opt.chunk_bytes / sizeof(double), 1, std::max<std::size_t>(1, G));
    const hsize_t dims[2] = {static_cast<hsize_t>(runs), static_cast<hsize_t>(G)};
    const hsize_t chunk[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
    Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose, "dataspace of " + s.name);
    Handle p(dcpl(2, chunk, true, true), H5Pclose, "creation list of " + s.name);
    const std::string link = link_name(s.name);
    Handle d(H5Dcreate2(group, link.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, p, H5P_DEFAULT), H5Dclose,
             "creating series " + s.name);
    if (runs && G) check(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.values.data()), "writing series " + s.name);
    write_string_attribute(d, "unit", s.unit);
    if (link != s.name) write_string_attribute(d, "name", s.name);
    progress(group, link);
  }
};

void fsync_path(const fs::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

// The host (sim/campaign_hdf5.cpp) has checked the options and made the columns and series.
void write_campaign_hdf5(const fs::path& file, const fs::path& tmp, const CampaignColumns& c, const CampaignSeries& s,
                         const json& attributes, const Hdf5StoreOptions& opt, void* progress_ctx,
                         kosmodyn_hdf5_progress after_dataset) {
  quiet_hdf5();
  if (!H5Zfilter_avail(H5Z_FILTER_DEFLATE) || !H5Zfilter_avail(H5Z_FILTER_SHUFFLE))
    throw std::runtime_error("HDF5: this HDF5 library has no deflate or shuffle filter");

  std::error_code ec;
  fs::remove(tmp, ec);  // a torn file of a killed writer: never read, replaced here
  try {
    {
      Handle fa(file_access(), H5Pclose, "file access list");
      Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fa), H5Fclose, "creating " + tmp.string());
      write_string_attribute(f, "format", "kosmodyn campaign hdf5 1");
      write_string_attribute(f, "kosmodyn_version", kVersion);
      write_json_attribute(f, "runs", static_cast<std::int64_t>(c.size()));
      for (const auto& [k, v] : attributes.items())
        if (k != "format" && k != "kosmodyn_version" && k != "runs") write_json_attribute(f, k, v);
      const Writer w{f, opt, progress_ctx, after_dataset};
      Handle gp(group_plist(), H5Pclose, "group list");
      Handle runs(H5Gcreate2(f, "runs", H5P_DEFAULT, gp, H5P_DEFAULT), H5Gclose, "creating /runs");
      w.column(runs, "index", H5T_STD_I64LE, H5T_NATIVE_INT64, c.index.data(), c.size(), true);
      w.strings(runs, "status", c.status);
      {
        std::vector<signed char> b(c.success.begin(), c.success.end());
        Handle bt(bool_type(), H5Tclose, "bool type");
        w.column(runs, "success", bt, bt, b.data(), b.size(), true);
      }
      w.strings(runs, "reason", c.reason);
      if (!c.reason_class.empty()) w.strings(runs, "reason_class", c.reason_class);
      Handle params(H5Gcreate2(runs, "parameters", H5P_DEFAULT, gp, H5P_DEFAULT), H5Gclose, "creating /runs/parameters");
      for (const auto& [k, v] : c.parameters) w.doubles(params, k, v);
      Handle metrics(H5Gcreate2(runs, "metrics", H5P_DEFAULT, gp, H5P_DEFAULT), H5Gclose, "creating /runs/metrics");
      for (const auto& [k, v] : c.metrics) w.doubles(metrics, k, v);
      for (const auto& [k, v] : c.text_metrics) w.strings(metrics, k, v);
      if (!s.empty()) {
        Handle sg(H5Gcreate2(f, "series", H5P_DEFAULT, gp, H5P_DEFAULT), H5Gclose, "creating /series");
        {
          const hsize_t dims[1] = {static_cast<hsize_t>(s.grid.size())};
          Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, "grid space");
          Handle p(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "grid list");
          H5Pset_obj_track_times(p, 0);
          Handle d(H5Dcreate2(sg, "grid", H5T_IEEE_F64LE, space, H5P_DEFAULT, p, H5P_DEFAULT), H5Dclose, "creating /series/grid");
          if (!s.grid.empty()) check(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.grid.data()), "writing the grid");
          write_string_attribute(d, "name", s.grid_name);
          write_string_attribute(d, "unit", s.grid_unit);
        }
        if (!s.off_grid.empty()) write_json_attribute(sg, "runs_off_grid", json(s.off_grid));
        for (const auto& sig : s.signals) w.series(sg, sig, c.size(), s.grid.size());
      }
      check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flushing " + tmp.string());
    }  // every handle closed: the file is complete on disk
    fsync_path(tmp, O_RDONLY);
    if (::rename(tmp.c_str(), file.c_str()) != 0)
      throw std::runtime_error("cannot rename " + tmp.string() + " to " + file.string() + ": " + std::strerror(errno));
    fsync_path(file.parent_path().empty() ? fs::path(".") : file.parent_path(), O_RDONLY | O_DIRECTORY);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

namespace {

std::vector<std::string> member_names(hid_t group) {
  H5G_info_t info;
  check(H5Gget_info(group, &info), "listing a group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    std::string name(static_cast<std::size_t>(std::max<ssize_t>(len, 0)), '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& fallback) {
  if (H5Aexists(obj, name.c_str()) <= 0) return fallback;
  Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "opening attribute " + name);
  Handle ft(H5Aget_type(a), H5Tclose, "attribute type");
  if (H5Tget_class(ft) != H5T_STRING) return fallback;
  Handle t(string_type(), H5Tclose, "string type");
  char* p = nullptr;
  check(H5Aread(a, t, &p), "reading attribute " + name);
  std::string s = p ? p : "";
  H5free_memory(p);
  return s;
}

std::size_t length_of(hid_t d) {
  Handle space(H5Dget_space(d), H5Sclose, "dataspace");
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  return static_cast<std::size_t>(dims[0]);
}

std::vector<double> read_doubles(hid_t d) {
  std::vector<double> v(length_of(d));
  if (!v.empty()) check(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "reading a column");
  return v;
}

std::vector<std::string> read_strings(hid_t d) {
  const std::size_t n = length_of(d);
  std::vector<char*> p(n, nullptr);
  Handle t(string_type(), H5Tclose, "string type");
  if (n) check(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), "reading a string column");
  std::vector<std::string> v;
  for (char* s : p) v.emplace_back(s ? s : "");
  Handle space(H5Dget_space(d), H5Sclose, "dataspace");
  if (n) H5Dvlen_reclaim(t, space, H5P_DEFAULT, p.data());
  return v;
}

bool is_string_dataset(hid_t d) {
  Handle t(H5Dget_type(d), H5Tclose, "dataset type");
  return H5Tget_class(t) == H5T_STRING;
}

}  // namespace

void read_campaign_hdf5(const fs::path& file, CampaignStore& st) {
  quiet_hdf5();
  Handle fa(file_access(), H5Pclose, "file access list");
  Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, fa), H5Fclose, "opening " + file.string() + " (not an HDF5 file?)");
  if (read_string_attribute(f, "format", "") != "kosmodyn campaign hdf5 1")
    throw std::runtime_error(file.string() + ": not a kosmodyn campaign store (attribute format)");
  {
    H5O_info_t info;
    check(H5Oget_info2(f, &info, H5O_INFO_NUM_ATTRS), "reading the root attributes");
    for (hsize_t i = 0; i < info.num_attrs; ++i) {
      const ssize_t len = H5Aget_name_by_idx(f, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      std::string name(static_cast<std::size_t>(std::max<ssize_t>(len, 0)), '\0');
      H5Aget_name_by_idx(f, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
      const std::string text = read_string_attribute(f, name, "\x01");
      if (text == "\x01") {  // a number
        Handle a(H5Aopen(f, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute " + name);
        Handle t(H5Aget_type(a), H5Tclose, "attribute type");
        if (H5Tget_class(t) == H5T_INTEGER) {
          std::int64_t x = 0;
          check(H5Aread(a, H5T_NATIVE_INT64, &x), "reading attribute " + name);
          st.attributes[name] = x;
        } else {
          double x = 0;
          check(H5Aread(a, H5T_NATIVE_DOUBLE, &x), "reading attribute " + name);
          st.attributes[name] = x;
        }
        continue;
      }
      const json j = json::parse(text, nullptr, false);
      st.attributes[name] = (!j.is_discarded() && (j.is_object() || j.is_array())) ? j : json(text);
    }
  }
  Handle runs(H5Gopen2(f, "runs", H5P_DEFAULT), H5Gclose, "opening /runs");
  CampaignColumns& c = st.runs;
  {
    Handle d(H5Dopen2(runs, "index", H5P_DEFAULT), H5Dclose, "opening /runs/index");
    c.index.resize(length_of(d));
    if (!c.index.empty()) check(H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.index.data()), "reading /runs/index");
  }
  {
    Handle d(H5Dopen2(runs, "success", H5P_DEFAULT), H5Dclose, "opening /runs/success");
    std::vector<signed char> b(length_of(d));
    if (!b.empty()) check(H5Dread(d, H5T_NATIVE_SCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data()), "reading /runs/success");
    for (const signed char x : b) c.success.push_back(x ? 1 : 0);
  }
  auto strings = [&](const char* name, std::vector<std::string>& out) {
    if (H5Lexists(runs, name, H5P_DEFAULT) <= 0) return;
    Handle d(H5Dopen2(runs, name, H5P_DEFAULT), H5Dclose, std::string("opening /runs/") + name);
    out = read_strings(d);
  };
  strings("status", c.status);
  strings("reason", c.reason);
  strings("reason_class", c.reason_class);
  auto numbers = [&](const char* group, std::vector<std::pair<std::string, std::vector<double>>>& out,
                     std::vector<std::pair<std::string, std::vector<std::string>>>* texts) {
    if (H5Lexists(runs, group, H5P_DEFAULT) <= 0) return;
    Handle g(H5Gopen2(runs, group, H5P_DEFAULT), H5Gclose, std::string("opening /runs/") + group);
    for (const auto& link : member_names(g)) {
      Handle d(H5Dopen2(g, link.c_str(), H5P_DEFAULT), H5Dclose, "opening " + link);
      const std::string name = read_string_attribute(d, "name", link);
      if (is_string_dataset(d)) {
        if (texts) texts->emplace_back(name, read_strings(d));
      } else {
        out.emplace_back(name, read_doubles(d));
      }
    }
  };
  numbers("parameters", c.parameters, nullptr);
  numbers("metrics", c.metrics, &c.text_metrics);
  if (H5Lexists(f, "series", H5P_DEFAULT) > 0) {
    Handle g(H5Gopen2(f, "series", H5P_DEFAULT), H5Gclose, "opening /series");
    CampaignSeries& s = st.series;
    for (const auto& link : member_names(g)) {
      Handle d(H5Dopen2(g, link.c_str(), H5P_DEFAULT), H5Dclose, "opening /series/" + link);
      if (link == "grid") {
        s.grid = read_doubles(d);
        s.grid_name = read_string_attribute(d, "name", "t");
        s.grid_unit = read_string_attribute(d, "unit", "s");
        continue;
      }
      CampaignSeries::Signal sig;
      sig.name = read_string_attribute(d, "name", link);
      sig.unit = read_string_attribute(d, "unit", "");
      Handle space(H5Dget_space(d), H5Sclose, "dataspace");
      hsize_t dims[2] = {0, 0};
      H5Sget_simple_extent_dims(space, dims, nullptr);
      sig.values.resize(static_cast<std::size_t>(dims[0] * dims[1]));
      if (!sig.values.empty())
        check(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, sig.values.data()), "reading /series/" + link);
      s.signals.push_back(std::move(sig));
    }
    if (H5Aexists(g, "runs_off_grid") > 0) {
      const json off = json::parse(read_string_attribute(g, "runs_off_grid", "[]"), nullptr, false);
      if (off.is_array())
        for (const auto& x : off) s.off_grid.push_back(x.get<std::int64_t>());
    }
  }
}

void hdf5_dataset_layout(const fs::path& file, const std::string& dataset, Hdf5DatasetLayout& L) {
  quiet_hdf5();
  Handle fa(file_access(), H5Pclose, "file access list");
  Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, fa), H5Fclose, "opening " + file.string());
  Handle d(H5Dopen2(f, dataset.c_str(), H5P_DEFAULT), H5Dclose, "opening " + dataset);
  Handle p(H5Dget_create_plist(d), H5Pclose, "creation list of " + dataset);
  Handle space(H5Dget_space(d), H5Sclose, "dataspace of " + dataset);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  L.dims.assign(dims.begin(), dims.end());
  L.chunked = H5Pget_layout(p) == H5D_CHUNKED;
  if (L.chunked) {
    std::vector<hsize_t> chunk(dims.size());
    H5Pget_chunk(p, rank, chunk.data());
    L.chunk.assign(chunk.begin(), chunk.end());
  }
  const int nf = H5Pget_nfilters(p);
  for (int i = 0; i < nf; ++i) {
    unsigned flags = 0, values[4] = {0, 0, 0, 0};
    std::size_t nv = 4;
    const H5Z_filter_t id = H5Pget_filter2(p, static_cast<unsigned>(i), &flags, &nv, values, 0, nullptr, nullptr);
    if (id == H5Z_FILTER_SHUFFLE) L.shuffle = true;
    if (id == H5Z_FILTER_DEFLATE) {
      L.deflate = true;
      L.deflate_level = nv > 0 ? values[0] : 0;
    }
  }
  Handle t(H5Dget_type(d), H5Tclose, "type of " + dataset);
  if (H5Tget_class(t) == H5T_FLOAT) H5Pget_fill_value(p, H5T_NATIVE_DOUBLE, &L.fill_value);
}


}  // namespace kosmodyn::plugin_hdf5

namespace {

// Runs f, turning its exceptions into a status and a message for the host (plugin_guard.hpp).
template <class F>
int guarded(F f, void* error_sink, kosmodyn_text_put put_error) {
  return kosmodyn::plugin::guarded(f, error_sink, put_error, "HDF5: unknown error");
}

}  // namespace

KOSMODYN_PLUGIN_EXPORT std::uint32_t kosmodyn_plugin_abi(void) { return KOSMODYN_PLUGIN_ABI; }
KOSMODYN_PLUGIN_EXPORT const char* kosmodyn_plugin_version(void) { return kosmodyn::kVersion; }

KOSMODYN_PLUGIN_EXPORT int kosmodyn_hdf5_write(const char* file, const char* temporary, const void* columns, const void* series,
                                               const void* attributes, const void* options, void* progress_ctx,
                                               kosmodyn_hdf5_progress progress, void* error_sink, kosmodyn_text_put put_error) {
  return guarded(
      [&] {
        kosmodyn::plugin_hdf5::write_campaign_hdf5(file, temporary, *static_cast<const kosmodyn::sim::CampaignColumns*>(columns),
                                                   *static_cast<const kosmodyn::sim::CampaignSeries*>(series),
                                                   *static_cast<const nlohmann::json*>(attributes),
                                                   *static_cast<const kosmodyn::sim::Hdf5StoreOptions*>(options), progress_ctx,
                                                   progress);
      },
      error_sink, put_error);
}

KOSMODYN_PLUGIN_EXPORT int kosmodyn_hdf5_read(const char* file, void* store, void* error_sink, kosmodyn_text_put put_error) {
  return guarded([&] { kosmodyn::plugin_hdf5::read_campaign_hdf5(file, *static_cast<kosmodyn::sim::CampaignStore*>(store)); },
                 error_sink, put_error);
}

KOSMODYN_PLUGIN_EXPORT int kosmodyn_hdf5_layout(const char* file, const char* dataset, void* layout, void* error_sink,
                                                kosmodyn_text_put put_error) {
  return guarded(
      [&] {
        kosmodyn::plugin_hdf5::hdf5_dataset_layout(file, dataset, *static_cast<kosmodyn::sim::Hdf5DatasetLayout*>(layout));
      },
      error_sink, put_error);
}
