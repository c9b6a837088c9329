#include "semloc/io/colmap_database.h"

#include <cmath>
#include <cstring>

#include "semloc/util/error.h"

#if SEMLOC_HAVE_SQLITE3
#include <sqlite3.h>
#endif

namespace semloc {

namespace fs = std::filesystem;

std::string colmapSiftNormalizationName(ColmapSiftNormalization n) {
  return n == ColmapSiftNormalization::kL1Root ? "l1-root" : "l2";
}

ColmapSiftNormalization colmapSiftNormalizationFromName(const std::string& name) {
  if (name == "l1-root") return ColmapSiftNormalization::kL1Root;
  if (name == "l2") return ColmapSiftNormalization::kL2;
  throw OptionError("unknown SIFT normalization '" + name + "' (expected l1-root, l2)");
}

cv::Mat siftDescriptorsFromColmap(const cv::Mat& descriptors, ColmapSiftNormalization n) {
  cv::Mat out;
  descriptors.convertTo(out, CV_32F);
  for (int r = 0; r < out.rows; ++r) {
    float* d = out.ptr<float>(r);
    double norm = 0;
    for (int c = 0; c < out.cols; ++c) {
      if (n == ColmapSiftNormalization::kL1Root) d[c] = (d[c] / 512.0f) * (d[c] / 512.0f);
      norm += double(d[c]) * d[c];
    }
    norm = std::sqrt(norm);
    for (int c = 0; c < out.cols; ++c)
      d[c] =
          norm > 0 ? std::min(255.0f, std::round(static_cast<float>(512.0 * d[c] / norm))) : 0.0f;
  }
  return out;
}

cv::Mat siftDescriptorsToColmap(const cv::Mat& descriptors, ColmapSiftNormalization n) {
  cv::Mat out(descriptors.rows, descriptors.cols, CV_8U);
  for (int r = 0; r < descriptors.rows; ++r) {
    const float* d = descriptors.ptr<float>(r);
    double norm = 0;
    for (int c = 0; c < descriptors.cols; ++c)
      norm += n == ColmapSiftNormalization::kL1Root ? std::abs(d[c]) : double(d[c]) * d[c];
    if (n == ColmapSiftNormalization::kL2) norm = std::sqrt(norm);
    for (int c = 0; c < descriptors.cols; ++c) {
      double v = norm > 0 ? std::abs(d[c]) / norm : 0.0;
      if (n == ColmapSiftNormalization::kL1Root) v = std::sqrt(v);
      out.at<uchar>(r, c) = static_cast<uchar>(std::min(255.0, std::round(512.0 * v)));
    }
  }
  return out;
}

#if SEMLOC_HAVE_SQLITE3

namespace {

struct Db {
  sqlite3* db = nullptr;
  ~Db() { sqlite3_close(db); }
};
struct Statement {
  sqlite3_stmt* st = nullptr;
  ~Statement() { sqlite3_finalize(st); }
};

// A blob of rows x cols elements of `elem` bytes as a Mat of `type`.
cv::Mat blobMat(sqlite3_stmt* st, int col, int64_t rows, int64_t cols, int type, size_t elem,
                const std::string& where) {
  const void* data = sqlite3_column_blob(st, col);
  const int64_t bytes = sqlite3_column_bytes(st, col);
  if (rows < 0 || cols < 0 || rows > (1 << 24) || cols > 4096 ||
      bytes != rows * cols * static_cast<int64_t>(elem))
    throw InputError(where + ": blob of " + std::to_string(bytes) + " bytes for " +
                     std::to_string(rows) + " x " + std::to_string(cols));
  cv::Mat m(static_cast<int>(rows), static_cast<int>(cols), type);
  if (bytes > 0) std::memcpy(m.data, data, static_cast<size_t>(bytes));
  return m;
}

}  // namespace

bool colmapDatabaseSupport() { return true; }

std::map<std::string, ColmapDbImage> readColmapDatabase(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path.string() + ": no such file");
  const std::string src = path.string();
  Db db;
  if (sqlite3_open_v2(path.c_str(), &db.db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
    throw InputError(src + ": cannot open as SQLite");
  auto prepare = [&](const char* sql, Statement& s) {
    if (sqlite3_prepare_v2(db.db, sql, -1, &s.st, nullptr) != SQLITE_OK)
      throw InputError(src + ": not a COLMAP database (" + sqlite3_errmsg(db.db) + ")");
  };
  std::map<std::string, ColmapDbImage> images;
  std::map<uint32_t, std::string> by_id;
  Statement im, kp, de;
  prepare("SELECT image_id, name, camera_id FROM images", im);
  int rc;
  while ((rc = sqlite3_step(im.st)) == SQLITE_ROW) {
    ColmapDbImage i;
    i.image_id = static_cast<uint32_t>(sqlite3_column_int64(im.st, 0));
    const auto* name = sqlite3_column_text(im.st, 1);
    i.name = name ? reinterpret_cast<const char*>(name) : "";
    i.camera_id = static_cast<uint32_t>(sqlite3_column_int64(im.st, 2));
    i.keypoints = cv::Mat(0, 2, CV_32F);
    by_id[i.image_id] = i.name;
    images[i.name] = std::move(i);
  }
  if (rc != SQLITE_DONE)
    throw InputError(src + ": corrupt database (" + sqlite3_errmsg(db.db) + ")");
  auto step = [&](Statement& s, const char* table, auto&& row) {
    while ((rc = sqlite3_step(s.st)) == SQLITE_ROW) {
      const auto id = static_cast<uint32_t>(sqlite3_column_int64(s.st, 0));
      const auto it = by_id.find(id);
      if (it == by_id.end())
        throw InputError(src + ": " + table + " of unknown image_id " + std::to_string(id));
      row(images[it->second], src + ": " + table + " of image '" + it->second + "'");
    }
    if (rc != SQLITE_DONE)
      throw InputError(src + ": corrupt database (" + sqlite3_errmsg(db.db) + ")");
  };
  prepare("SELECT image_id, rows, cols, data FROM keypoints", kp);
  step(kp, "keypoints", [&](ColmapDbImage& i, const std::string& where) {
    const int64_t cols = sqlite3_column_int64(kp.st, 2);
    if (cols != 2 && cols != 4 && cols != 6)
      throw InputError(where + ": " + std::to_string(cols) + " columns (expected 2, 4 or 6)");
    i.keypoints = blobMat(kp.st, 3, sqlite3_column_int64(kp.st, 1), cols, CV_32F, 4, where);
    for (int r = 0; r < i.keypoints.rows; ++r)
      for (int c = 0; c < i.keypoints.cols; ++c)
        if (!std::isfinite(i.keypoints.at<float>(r, c)))
          throw InputError(where + ": keypoint " + std::to_string(r) + " is not finite");
  });
  prepare("SELECT image_id, rows, cols, data FROM descriptors", de);
  step(de, "descriptors", [&](ColmapDbImage& i, const std::string& where) {
    i.descriptors = blobMat(de.st, 3, sqlite3_column_int64(de.st, 1),
                            sqlite3_column_int64(de.st, 2), CV_8U, 1, where);
  });
  for (const auto& [name, i] : images)
    if (!i.descriptors.empty() && i.descriptors.rows != i.keypoints.rows)
      throw InputError(src + ": image '" + name + "' has " + std::to_string(i.keypoints.rows) +
                       " keypoints and " + std::to_string(i.descriptors.rows) + " descriptors");
  return images;
}

namespace {

// COLMAP 3.8's schema (its src/base/database.cc).
const char* kSchema = R"(
CREATE TABLE cameras (camera_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL,
  model INTEGER NOT NULL, width INTEGER NOT NULL, height INTEGER NOT NULL, params BLOB,
  prior_focal_length INTEGER NOT NULL);
CREATE TABLE images (image_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL,
  name TEXT NOT NULL UNIQUE, camera_id INTEGER NOT NULL, prior_qw REAL, prior_qx REAL,
  prior_qy REAL, prior_qz REAL, prior_tx REAL, prior_ty REAL, prior_tz REAL,
  CONSTRAINT image_id_check CHECK(image_id >= 0 and image_id < 2147483647),
  FOREIGN KEY(camera_id) REFERENCES cameras(camera_id));
CREATE UNIQUE INDEX index_name ON images(name);
CREATE TABLE keypoints (image_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL,
  cols INTEGER NOT NULL, data BLOB,
  FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE descriptors (image_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL,
  cols INTEGER NOT NULL, data BLOB,
  FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE matches (pair_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL,
  cols INTEGER NOT NULL, data BLOB);
CREATE TABLE two_view_geometries (pair_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL,
  cols INTEGER NOT NULL, data BLOB, config INTEGER NOT NULL, F BLOB, E BLOB, H BLOB, qvec BLOB,
  tvec BLOB);
)";

class Writer {
 public:
  explicit Writer(const fs::path& path) : src_(path.string()) {
    if (sqlite3_open(path.c_str(), &db_.db) != SQLITE_OK) fail("cannot create");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(src_ + ": " + what + " (" + sqlite3_errmsg(db_.db) + ")");
  }
  void exec(const char* sql) {
    if (sqlite3_exec(db_.db, sql, nullptr, nullptr, nullptr) != SQLITE_OK) fail("cannot write");
  }
  // One row: integers, then a text (when not null), then blobs, bound in that order.
  void insert(const char* sql, const std::vector<int64_t>& ints, const std::string* text,
              const std::vector<std::pair<const void*, size_t>>& blobs) {
    Statement st;
    if (sqlite3_prepare_v2(db_.db, sql, -1, &st.st, nullptr) != SQLITE_OK) fail("cannot write");
    int i = 1;
    for (int64_t v : ints) sqlite3_bind_int64(st.st, i++, v);
    if (text) sqlite3_bind_text(st.st, i++, text->c_str(), -1, SQLITE_TRANSIENT);
    for (const auto& [data, n] : blobs)
      sqlite3_bind_blob(st.st, i++, data, static_cast<int>(n), SQLITE_TRANSIENT);
    if (sqlite3_step(st.st) != SQLITE_DONE) fail("cannot write");
  }

 private:
  std::string src_;
  Db db_;
};

}  // namespace

void writeColmapDatabase(const fs::path& path, const ColmapModel& model,
                         const std::map<uint32_t, cv::Mat>& descriptors,
                         const std::vector<ColmapDbMatches>& matches) {
  fs::path tmp = path;
  tmp += ".partial";
  std::error_code ec;
  fs::remove(tmp, ec);
  try {
    Writer w(tmp);
    w.exec(kSchema);
    w.exec("BEGIN TRANSACTION");
    for (const auto& [id, c] : model.cameras)
      w.insert(
          "INSERT INTO cameras (camera_id, model, width, height, prior_focal_length, params) "
          "VALUES (?, ?, ?, ?, 0, ?)",
          {id, colmapModelId(c.model), static_cast<int64_t>(c.width),
           static_cast<int64_t>(c.height)},
          nullptr, {{c.params.data(), c.params.size() * sizeof(double)}});
    for (const auto& [id, im] : model.images) {
      w.insert("INSERT INTO images (image_id, camera_id, name) VALUES (?, ?, ?)",
               {id, im.camera_id}, &im.name, {});
      std::vector<float> kp;
      for (const auto& p : im.points)
        kp.insert(kp.end(), {static_cast<float>(p.x), static_cast<float>(p.y)});
      w.insert("INSERT INTO keypoints (image_id, rows, cols, data) VALUES (?, ?, 2, ?)",
               {id, static_cast<int64_t>(im.points.size())}, nullptr,
               {{kp.data(), kp.size() * sizeof(float)}});
      const auto d = descriptors.find(id);
      if (d == descriptors.end()) continue;
      if (d->second.type() != CV_8U || d->second.rows != static_cast<int>(im.points.size()) ||
          !d->second.isContinuous())
        throw InputError(path.string() + ": descriptors of image " + std::to_string(id) +
                         " are not one uint8 row per 2D point");
      w.insert("INSERT INTO descriptors (image_id, rows, cols, data) VALUES (?, ?, ?, ?)",
               {id, d->second.rows, d->second.cols}, nullptr,
               {{d->second.data, d->second.total()}});
    }
    for (const auto& m : matches) {
      const bool swap = m.image0 > m.image1;
      std::vector<uint32_t> data;
      for (const auto& [a, b] : m.matches) data.insert(data.end(), {swap ? b : a, swap ? a : b});
      const int64_t lo = swap ? m.image1 : m.image0, hi = swap ? m.image0 : m.image1;
      const int64_t pair_id = lo * 2147483647 + hi;
      const std::pair<const void*, size_t> blob{data.data(), data.size() * sizeof(uint32_t)};
      const auto rows = static_cast<int64_t>(m.matches.size());
      w.insert("INSERT INTO matches (pair_id, rows, cols, data) VALUES (?, ?, 2, ?)",
               {pair_id, rows}, nullptr, {blob});
      w.insert(
          "INSERT INTO two_view_geometries (pair_id, rows, cols, config, data) "
          "VALUES (?, ?, 2, 2, ?)",
          {pair_id, rows}, nullptr, {blob});
    }
    w.exec("COMMIT");
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path.string() + ": cannot write (" + ec.message() + ")");
}

#else  // !SEMLOC_HAVE_SQLITE3

void writeColmapDatabase(const fs::path& path, const ColmapModel&,
                         const std::map<uint32_t, cv::Mat>&, const std::vector<ColmapDbMatches>&) {
  throw InputError(path.string() +
                   ": semloc was built without SQLite support for COLMAP databases (install "
                   "libsqlite3-dev, then rebuild)");
}

bool colmapDatabaseSupport() { return false; }

std::map<std::string, ColmapDbImage> readColmapDatabase(const fs::path& path) {
  throw InputError(path.string() +
                   ": semloc was built without SQLite support for COLMAP databases (install "
                   "libsqlite3-dev, then rebuild)");
}

#endif

}  // namespace semloc
