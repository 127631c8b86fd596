#include "data/corpus_cache.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <type_traits>

#include "bvh/bvh.h"
#include "data/content_hash.h"
#include "io/file_io.h"

namespace mofa {
namespace {

constexpr char kMagic[8] = {'M', 'O', 'F', 'A', 'C', 'R', 'P', '\0'};
// The payload layout's version (bump when it changes) combined with the
// builder's, so clips built by an older clip_from_bvh are never reused.
constexpr uint32_t kLayoutVersion = 1;
constexpr uint32_t kVersion = kLayoutVersion * 1000 + kBvhBuilderVersion;
constexpr size_t kHeaderSize = 8 + 4 + 8 + 8;

class Writer {
 public:
  template <typename T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "pod only");
    bytes(&v, sizeof v);
  }
  void bytes(const void* p, size_t n) { out_.append(static_cast<const char*>(p), n); }
  void str(const std::string& s) {
    pod<uint32_t>(static_cast<uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  template <typename T>
  void vec(const std::vector<T>& v) {
    pod<uint64_t>(v.size());
    bytes(v.data(), v.size() * sizeof(T));
  }
  std::string& data() { return out_; }

 private:
  std::string out_;
};

// Every read checks the remaining size first, so a corrupt count cannot make
// it allocate or read out of bounds.
class Reader {
 public:
  Reader(const char* p, size_t n) : p_(p), end_(p + n) {}
  bool ok() const { return ok_; }
  template <typename T>
  T pod() {
    T v{};
    bytes(&v, sizeof v);
    return v;
  }
  void bytes(void* dst, size_t n) {
    if (!ok_ || static_cast<size_t>(end_ - p_) < n) {
      ok_ = false;
      return;
    }
    std::memcpy(dst, p_, n);
    p_ += n;
  }
  std::string str() {
    const uint32_t n = pod<uint32_t>();
    if (!ok_ || static_cast<size_t>(end_ - p_) < n) {
      ok_ = false;
      return {};
    }
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  template <typename T>
  void vec(std::vector<T>* v) {
    const uint64_t n = pod<uint64_t>();
    if (!ok_ || n > static_cast<uint64_t>(end_ - p_) / sizeof(T)) {
      ok_ = false;
      return;
    }
    v->resize(n);
    bytes(v->data(), n * sizeof(T));
  }
  bool at_end() const { return p_ == end_; }

 private:
  const char* p_;
  const char* end_;
  bool ok_ = true;
};

void write_skeleton(Writer& w, const Skeleton& s) {
  w.pod<uint32_t>(static_cast<uint32_t>(s.names.size()));
  for (const std::string& n : s.names) w.str(n);
  w.vec(s.parents);
  w.vec(s.offsets);
  w.vec(s.end_sites);
  w.vec(s.has_end_site);
}

void read_skeleton(Reader& r, Skeleton* s) {
  const uint32_t n = r.pod<uint32_t>();
  for (uint32_t i = 0; r.ok() && i < n; ++i) s->names.push_back(r.str());
  r.vec(&s->parents);
  r.vec(&s->offsets);
  r.vec(&s->end_sites);
  r.vec(&s->has_end_site);
}

}  // namespace

bool write_corpus_cache(const std::string& path, const std::vector<CacheInput>& inputs, const Corpus& corpus,
                        std::string* error) {
  Writer w;
  w.pod<uint64_t>(inputs.size());
  for (const CacheInput& in : inputs) {
    w.str(in.rel_path);
    w.pod(in.size);
    w.pod(in.mtime_ns);
    w.pod(in.hash);
  }
  w.pod<uint64_t>(corpus.clips.size());
  for (size_t i = 0; i < corpus.clips.size(); ++i) {
    const ClipInfo& info = corpus.infos[i];
    w.str(info.path);
    w.str(info.dataset);
    w.str(info.content);
    w.str(info.style);
    const Clip& c = corpus.clips[i];
    write_skeleton(w, c.skeleton);
    w.pod(c.fps);
    w.pod<int32_t>(c.num_frames);
    w.vec(c.rotations);
    w.vec(c.root_positions);
  }
  w.pod<uint64_t>(corpus.warnings.size());
  for (const std::string& s : corpus.warnings) w.str(s);

  const std::string& payload = w.data();
  std::string header(kMagic, sizeof kMagic);
  const uint64_t size = payload.size(), hash = content_hash(payload.data(), payload.size());
  header.append(reinterpret_cast<const char*>(&kVersion), 4);
  header.append(reinterpret_cast<const char*>(&size), 8);
  header.append(reinterpret_cast<const char*>(&hash), 8);

  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  // write_file_atomic's temp name is per process: two processes building
  // the same cache (ctest runs tests in parallel) never share one.
  return write_file_atomic(path, header + payload, error);
}

// The cache file mapped read-only. Copying it into a fresh buffer costs more
// than the rest of the load on a VM, where every newly touched page faults
// into the hypervisor; the page cache's pages are already backed.
class MappedFile {
 public:
  bool open(const std::string& path, std::string* error) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      *error = path + ":0: cannot open: " + std::strerror(errno);
      return false;
    }
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      *error = path + ":0: not a regular file";
      return false;
    }
    size_ = static_cast<size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p == MAP_FAILED) {
        ::close(fd);
        *error = path + ":0: cannot map: " + std::strerror(errno);
        return false;
      }
      data_ = static_cast<const char*>(p);
    }
    ::close(fd);
    return true;
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<char*>(data_), size_);
  }
  const char* data() const { return data_; }
  size_t size() const { return size_; }

 private:
  const char* data_ = nullptr;
  size_t size_ = 0;
};

bool read_corpus_cache(const std::string& path, std::vector<CacheInput>* inputs, Corpus* corpus,
                       std::string* error) {
  MappedFile file;
  if (!file.open(path, error)) return false;
  uint32_t version = 0;
  uint64_t size = 0, hash = 0;
  if (file.size() < kHeaderSize || std::memcmp(file.data(), kMagic, sizeof kMagic) != 0) {
    *error = path + ":0: not a corpus cache";
    return false;
  }
  std::memcpy(&version, file.data() + 8, 4);
  std::memcpy(&size, file.data() + 12, 8);
  std::memcpy(&hash, file.data() + 20, 8);
  if (version != kVersion) {
    *error = path + ":0: cache version " + std::to_string(version) + ", this build writes " +
             std::to_string(kVersion);
    return false;
  }
  if (size != file.size() - kHeaderSize || content_hash(file.data() + kHeaderSize, size) != hash) {
    *error = path + ":0: truncated or corrupt";
    return false;
  }

  Reader r(file.data() + kHeaderSize, size);
  const uint64_t num_inputs = r.pod<uint64_t>();
  inputs->clear();
  for (uint64_t i = 0; r.ok() && i < num_inputs; ++i) {
    CacheInput in;
    in.rel_path = r.str();
    in.size = r.pod<uint64_t>();
    in.mtime_ns = r.pod<int64_t>();
    in.hash = r.pod<uint64_t>();
    inputs->push_back(std::move(in));
  }
  const uint64_t num_clips = r.pod<uint64_t>();
  corpus->infos.clear();
  corpus->clips.clear();
  for (uint64_t i = 0; r.ok() && i < num_clips; ++i) {
    ClipInfo info;
    info.path = r.str();
    info.dataset = r.str();
    info.content = r.str();
    info.style = r.str();
    Clip c;
    read_skeleton(r, &c.skeleton);
    c.fps = r.pod<float>();
    c.num_frames = r.pod<int32_t>();
    r.vec(&c.rotations);
    r.vec(&c.root_positions);
    std::string why;
    if (r.ok() && !c.valid(&why)) {
      *error = path + ":0: clip " + info.path + " in the cache is invalid: " + why;
      return false;
    }
    corpus->infos.push_back(std::move(info));
    corpus->clips.push_back(std::move(c));
  }
  const uint64_t num_warnings = r.pod<uint64_t>();
  corpus->warnings.clear();
  for (uint64_t i = 0; r.ok() && i < num_warnings; ++i) corpus->warnings.push_back(r.str());
  if (!r.ok() || !r.at_end()) {
    *error = path + ":0: corrupt (sizes inside do not add up)";
    return false;
  }
  return true;
}

}  // namespace mofa
