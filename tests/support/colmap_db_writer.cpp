#include "support/colmap_db_writer.h"

#include <cmath>
#include <stdexcept>

#if SEMLOC_HAVE_SQLITE3
#include <sqlite3.h>
#endif

namespace semloc::test {

#if SEMLOC_HAVE_SQLITE3

namespace {

// COLMAP 3.8's schema (src/base/database.cc).
const char* kSchema = R"(
CREATE TABLE IF NOT EXISTS cameras (camera_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL,
  model INTEGER NOT NULL, width INTEGER NOT NULL, height INTEGER NOT NULL, params BLOB,
  prior_focal_length INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS images (image_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL,
  name TEXT NOT NULL UNIQUE, camera_id INTEGER NOT NULL, prior_qw REAL, prior_qx REAL,
  prior_qy REAL, prior_qz REAL, prior_tx REAL, prior_ty REAL, prior_tz REAL,
  CONSTRAINT image_id_check CHECK(image_id >= 0 and image_id < 2147483647),
  FOREIGN KEY(camera_id) REFERENCES cameras(camera_id));
CREATE UNIQUE INDEX IF NOT EXISTS index_name ON images(name);
CREATE TABLE IF NOT EXISTS keypoints (image_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB,
  FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS descriptors (image_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB,
  FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS matches (pair_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB);
CREATE TABLE IF NOT EXISTS two_view_geometries (pair_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB, config INTEGER NOT NULL, F BLOB,
  E BLOB, H BLOB, qvec BLOB, tvec BLOB);
)";

sqlite3* handle(void* p) { return static_cast<sqlite3*>(p); }

void check(int rc, sqlite3* db, const std::string& what) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE)
    throw std::runtime_error("colmap db writer: " + what + ": " + sqlite3_errmsg(db));
}

// Runs `sql` with blobs/integers bound in order (ints as int64, Mats as blobs).
void insert(sqlite3* db, const std::string& sql, const std::vector<int64_t>& ints,
            const std::vector<const cv::Mat*>& blobs) {
  sqlite3_stmt* st = nullptr;
  check(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), db, sql);
  int i = 1;
  for (int64_t v : ints) sqlite3_bind_int64(st, i++, v);
  for (const cv::Mat* m : blobs)
    sqlite3_bind_blob(st, i++, m->data, static_cast<int>(m->total() * m->elemSize()),
                      SQLITE_TRANSIENT);
  check(sqlite3_step(st), db, sql);
  sqlite3_finalize(st);
}

}  // namespace

ColmapDbWriter::ColmapDbWriter(const std::filesystem::path& path, bool replace) {
  if (replace) std::filesystem::remove(path);
  sqlite3* db = nullptr;
  check(sqlite3_open(path.c_str(), &db), db, "open");
  db_ = db;
  sql(kSchema);
}

ColmapDbWriter::~ColmapDbWriter() { sqlite3_close(handle(db_)); }

void ColmapDbWriter::sql(const std::string& statement) {
  check(sqlite3_exec(handle(db_), statement.c_str(), nullptr, nullptr, nullptr), handle(db_),
        statement);
}

void ColmapDbWriter::camera(int id, int model_id, int width, int height,
                            const std::vector<double>& params) {
  const cv::Mat p(1, static_cast<int>(params.size()), CV_64F, const_cast<double*>(params.data()));
  insert(handle(db_),
         "INSERT INTO cameras (camera_id, model, width, height, prior_focal_length, params) "
         "VALUES (?, ?, ?, ?, 0, ?)",
         {id, model_id, width, height}, {&p});
}

void ColmapDbWriter::image(int id, const std::string& name, int camera_id) {
  sqlite3_stmt* st = nullptr;
  check(sqlite3_prepare_v2(handle(db_),
                           "INSERT INTO images (image_id, name, camera_id) VALUES (?, ?, ?)", -1,
                           &st, nullptr),
        handle(db_), "image");
  sqlite3_bind_int64(st, 1, id);
  sqlite3_bind_text(st, 2, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(st, 3, camera_id);
  check(sqlite3_step(st), handle(db_), "image");
  sqlite3_finalize(st);
}

void ColmapDbWriter::features(int image_id, const cv::Mat& keypoints, const cv::Mat& descriptors) {
  insert(handle(db_), "INSERT INTO keypoints (image_id, rows, cols, data) VALUES (?, ?, ?, ?)",
         {image_id, keypoints.rows, keypoints.cols}, {&keypoints});
  insert(handle(db_), "INSERT INTO descriptors (image_id, rows, cols, data) VALUES (?, ?, ?, ?)",
         {image_id, descriptors.rows, descriptors.cols}, {&descriptors});
}

void ColmapDbWriter::matches(int id0, int id1, const cv::Mat& m, int config) {
  cv::Mat pairs = m.clone();
  if (id0 > id1) {
    std::swap(id0, id1);
    for (int r = 0; r < pairs.rows; ++r) std::swap(pairs.at<int>(r, 0), pairs.at<int>(r, 1));
  }
  const int64_t pair_id = int64_t{id0} * 2147483647 + id1;
  insert(handle(db_), "INSERT INTO matches (pair_id, rows, cols, data) VALUES (?, ?, 2, ?)",
         {pair_id, pairs.rows}, {&pairs});
  insert(handle(db_),
         "INSERT INTO two_view_geometries (pair_id, rows, cols, config, data) "
         "VALUES (?, ?, 2, ?, ?)",
         {pair_id, pairs.rows, config}, {&pairs});
}

#else

void ColmapDbWriter::matches(int, int, const cv::Mat&, int) {}

ColmapDbWriter::ColmapDbWriter(const std::filesystem::path&, bool) {
  throw std::runtime_error("colmap db writer: built without SQLite");
}
ColmapDbWriter::~ColmapDbWriter() = default;
void ColmapDbWriter::sql(const std::string&) {}
void ColmapDbWriter::camera(int, int, int, int, const std::vector<double>&) {}
void ColmapDbWriter::image(int, const std::string&, int) {}
void ColmapDbWriter::features(int, const cv::Mat&, const cv::Mat&) {}

#endif

cv::Mat colmapRootSift(const cv::Mat& opencv_sift) {
  cv::Mat out(opencv_sift.rows, opencv_sift.cols, CV_8U);
  for (int r = 0; r < opencv_sift.rows; ++r) {
    double l1 = 0;
    for (int c = 0; c < opencv_sift.cols; ++c) l1 += opencv_sift.at<float>(r, c);
    for (int c = 0; c < opencv_sift.cols; ++c) {
      const double v = l1 > 0 ? 512.0 * std::sqrt(opencv_sift.at<float>(r, c) / l1) : 0.0;
      out.at<uchar>(r, c) = static_cast<uchar>(std::min(255.0, std::round(v)));
    }
  }
  return out;
}

}  // namespace semloc::test
