#include "semloc/map/map_builder.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <type_traits>
#include <utility>

#include "semloc/map/image_pairs.h"
#include "semloc/map/keyframes.h"
#include "semloc/map/landmark_labels.h"
#include "semloc/map/map_features.h"
#include "semloc/map/map_ops.h"
#include "semloc/map/map_points.h"
#include "semloc/map/tracks.h"
#include "semloc/util/error.h"
#include "semloc/util/statistics.h"
#include "semloc/util/stopwatch.h"

namespace semloc {

namespace {

// Runs one stage and records its wall time in the stats; returns what the stage returns.
template <class Stage>
auto timed(MapBuildStats& st, const char* stage, Stage&& run) {
  const Stopwatch sw;
  if constexpr (std::is_void_v<decltype(run())>) {
    run();
    st.timings.push_back({stage, sw.seconds()});
  } else {
    auto out = run();
    st.timings.push_back({stage, sw.seconds()});
    return out;
  }
}

std::vector<size_t> frameSizes(const std::vector<MapFrame>& frames) {
  std::vector<size_t> n;
  for (const auto& f : frames) n.push_back(f.size());
  return n;
}

// Stages 1-2: keyframes, then their features (the map's frames, camera and classes).
KeyframeViews keyframesAndFeatures(const MapSequence& seq, const MapBuildOptions& options,
                                   const BuildRun& run, SparseMap& map, MapBuildStats& st,
                                   Keyframes& kf) {
  kf = timed(st, "keyframes", [&] {
    return selectKeyframes(
        surveyPoses(seq, options.pose_noise_cm, options.pose_noise_deg, options.seed),
        options.keyframe_min_baseline_m, options.keyframe_min_rotation_deg);
  });
  st.keyframes = static_cast<int>(kf.size());
  map.camera = seq.camera;
  map.extractor = options.extractor;
  map.classes = seq.detections ? seq.detections->classes : ClassSet::defaultIss();
  MapFeatures features = timed(st, "features", [&] {
    return extractFeatures(seq, kf, options.extractor, options.keep == "static", map.classes, run);
  });
  st.keypoints = features.keypoints;
  map.frames = std::move(features.frames);
  map.descriptor_norm = features.descriptor_norm;
  return keyframeViews(kf.T_world_cam, std::move(features.normalized), seq.camera.meanFocal());
}

// Stages 3-6: vocabulary and database, pairs, verified matches, tracks.
TrackSet matchFrames(const MapBuildOptions& options, const VocabularyTree* given_vocabulary,
                     const Keyframes& kf, const KeyframeViews& views, const BuildRun& run,
                     SparseMap& map, MapBuildStats& st) {
  timed(st, "vocabulary", [&] {
    map.vocabulary =
        trainVocabulary(map.frames, map.binaryDescriptors(), options.vocabulary, given_vocabulary);
    map.rebuildDatabase();
  });
  const ImagePairs pairs = timed(st, "pairs", [&] {
    return selectPairs(map.database, kf.size(), options.temporal_neighbours,
                       options.retrieval_candidates);
  });
  st.temporal_pairs = pairs.temporal;
  st.pairs = static_cast<int>(pairs.pairs.size());
  st.retrieval_pairs = st.pairs - st.temporal_pairs;
  const PairMatchOptions match_options{options.matcher, options.extractor.name, map.descriptor_norm,
                                       views.focal, options.epipolar_threshold_px};
  const auto matches = timed(st, "matching", [&] {
    return matchAndVerify(map.frames, views.normalized, kf.T_world_cam, pairs, match_options, run);
  });
  for (const auto& m : matches) {
    st.matches += m.raw;
    st.verified_matches += m.verified.size();
  }
  TrackSet tracks = timed(st, "tracks", [&] {
    return buildTracks(frameSizes(map.frames), matches, options.min_track_length);
  });
  st.tracks = tracks.all;
  st.tracks_inconsistent = tracks.inconsistent;
  st.tracks_short = tracks.too_short;
  return tracks;
}

// Stages 7-9: triangulation, bundle adjustment, the checked, labelled and linked landmarks.
void landmarksFromTracks(const MapBuildOptions& options, const TrackSet& tracks,
                         KeyframeViews& views, const BuildRun& run, SparseMap& map,
                         MapBuildStats& st) {
  const PointCheckOptions checks{options.min_triangulation_angle_deg,
                                 options.max_reprojection_error_px};
  TriangulatedPoints points =
      timed(st, "triangulation", [&] { return triangulate(tracks.tracks, views, checks, run); });
  st.rejected_angle = points.rejected_angle;
  st.rejected_reprojection = points.rejected_reprojection;
  st.rejected_cheirality = points.rejected_cheirality;
  const BundleResult ba = timed(
      st, "bundle", [&] { return bundleAdjustMap(views, points, map.frames, options.bundle); });
  st.median_reprojection_px_before_ba = ba.median_reprojection_px_before;
  st.bundle = ba.report;
  timed(st, "landmarks", [&] {
    CheckedLandmarks checked = checkLandmarks(points, views, checks);
    labelLandmarks(map.frames, checked.landmarks);
    linkLandmarks(map.frames, checked.landmarks);
    map.landmarks = std::move(checked.landmarks);
    st.rejected_reprojection += checked.rejected;
    st.median_reprojection_px = median(checked.errors_px);
    st.median_triangulation_angle_deg = median(checked.angles_deg);
    st.landmarks_all = map.landmarks.size();
  });
}

}  // namespace

void MapBuildOptions::Check() const {
  extractor.Check();
  matcher.Check();
  bundle.Check();
  vocabulary.Check();
  require(keyframe_min_baseline_m >= 0 && keyframe_min_rotation_deg >= 0,
          "keyframe thresholds must be >= 0");
  require(temporal_neighbours >= 0 && retrieval_candidates >= 0, "pair counts must be >= 0");
  require(temporal_neighbours + retrieval_candidates > 0,
          "no pairs: temporal neighbours and retrieval candidates both 0");
  require(epipolar_threshold_px > 0, "epipolar threshold must be > 0");
  require(min_track_length >= 2, "minimum track length must be >= 2");
  require(min_triangulation_angle_deg >= 0 && min_triangulation_angle_deg < 90,
          "triangulation angle must be in [0, 90)");
  require(max_reprojection_error_px > 0, "reprojection threshold must be > 0");
  require(keep == "all" || keep == "static", "keep must be all or static");
  require(threads >= 0, "threads must be >= 0 (0 = all cores)");
  require(pose_noise_cm >= 0 && pose_noise_deg >= 0 && std::isfinite(pose_noise_cm) &&
              std::isfinite(pose_noise_deg),
          "pose noise must be finite and >= 0");
}

nlohmann::json MapBuildOptions::toJson() const {
  return {
      {"extractor", extractor.toJson()},
      {"matcher", {{"ratio", matcher.ratio}, {"mutual", matcher.mutual}, {"seed", matcher.seed}}},
      {"keyframe_min_baseline_m", keyframe_min_baseline_m},
      {"keyframe_min_rotation_deg", keyframe_min_rotation_deg},
      {"temporal_neighbours", temporal_neighbours},
      {"retrieval_candidates", retrieval_candidates},
      {"epipolar_threshold_px", epipolar_threshold_px},
      {"min_track_length", min_track_length},
      {"min_triangulation_angle_deg", min_triangulation_angle_deg},
      {"max_reprojection_error_px", max_reprojection_error_px},
      {"bundle",
       {{"refine_poses", bundle.refine_poses},
        {"loss", bundle.loss},
        {"loss_scale_px", bundle.loss_scale_px},
        {"max_iterations", bundle.max_iterations}}},
      {"vocabulary",
       {{"branching", vocabulary.branching},
        {"depth", vocabulary.depth},
        {"seed", vocabulary.seed}}},
      {"keep", keep},
      {"pose_noise_cm", pose_noise_cm},
      {"pose_noise_deg", pose_noise_deg},
      {"seed", seed}};
}

nlohmann::json MapBuildStats::toJson() const {
  nlohmann::json t = nlohmann::json::array();
  for (const auto& s : timings) t.push_back({{"stage", s.stage}, {"seconds", s.seconds}});
  return {{"images", images},
          {"keyframes", keyframes},
          {"pairs", pairs},
          {"temporal_pairs", temporal_pairs},
          {"retrieval_pairs", retrieval_pairs},
          {"keypoints", keypoints},
          {"matches", matches},
          {"verified_matches", verified_matches},
          {"tracks", tracks},
          {"tracks_inconsistent", tracks_inconsistent},
          {"tracks_short", tracks_short},
          {"rejected_angle", rejected_angle},
          {"rejected_reprojection", rejected_reprojection},
          {"rejected_cheirality", rejected_cheirality},
          {"landmarks_all", landmarks_all},
          {"landmarks", landmarks},
          {"observations", observations},
          {"median_reprojection_px_before_ba", median_reprojection_px_before_ba},
          {"median_reprojection_px", median_reprojection_px},
          {"median_triangulation_angle_deg", median_triangulation_angle_deg},
          {"bundle",
           {{"initial_rms_px", bundle.initial_rms_px},
            {"final_rms_px", bundle.final_rms_px},
            {"iterations", bundle.iterations},
            {"solver", bundle.solver}}},
          {"timings", t},
          {"total_seconds", total_seconds}};
}

std::string MapBuildStats::toText() const {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3);
  o << "images " << images << ", keyframes " << keyframes << ", keypoints " << keypoints << "\n"
    << "pairs " << pairs << " (" << temporal_pairs << " temporal, " << retrieval_pairs
    << " from retrieval)\n"
    << "matches " << matches << ", verified " << verified_matches << "\n"
    << "tracks " << tracks << " (dropped: " << tracks_inconsistent << " inconsistent, "
    << tracks_short << " short)\n"
    << "rejected: " << rejected_angle << " small angle, " << rejected_reprojection
    << " reprojection, " << rejected_cheirality << " behind a camera\n"
    << "landmarks " << landmarks_all << " triangulated, " << landmarks << " kept, " << observations
    << " observations\n"
    << "median reprojection error " << median_reprojection_px_before_ba << " px before BA, "
    << median_reprojection_px << " px after (rms " << bundle.initial_rms_px << " -> "
    << bundle.final_rms_px << ", " << bundle.iterations << " iterations, " << bundle.solver << ")\n"
    << "median triangulation angle " << median_triangulation_angle_deg << " deg\n"
    << "timings:\n";
  for (const auto& t : timings)
    o << "  " << std::left << std::setw(14) << t.stage << t.seconds << " s\n";
  o << "  " << std::left << std::setw(14) << "total" << total_seconds << " s\n";
  return o.str();
}

MapBuildResult buildMap(const MapSequence& seq, const MapBuildOptions& options,
                        const VocabularyTree* given_vocabulary, const BuildProgress& progress) {
  options.Check();
  if (seq.images.empty()) throw InputError("mapping sequence has no images");
  if (options.keep == "static" && !seq.detections)
    throw InputError("--keep static needs detections, and the sequence has none");
  const Stopwatch total;
  MapBuildResult result;
  MapBuildStats& st = result.stats;
  SparseMap& map = result.map;
  const BuildRun run(options.threads, progress);
  st.images = static_cast<int>(seq.images.size());
  Keyframes kf;
  KeyframeViews views = keyframesAndFeatures(seq, options, run, map, st, kf);
  const TrackSet tracks = matchFrames(options, given_vocabulary, kf, views, run, map, st);
  landmarksFromTracks(options, tracks, views, run, map, st);
  if (options.keep == "static")  // 10. the semantic map
    timed(st, "prune", [&] { map = pruneMap(map, map.classes.staticMask(), "static"); });
  st.landmarks = map.landmarks.size();
  st.observations = map.numObservations();
  st.total_seconds = total.seconds();
  map.build = {{"options", options.toJson()},
               {"camera_source", seq.camera_source},
               {"detections_source", seq.detections_source},
               {"stats", st.toJson()}};
  // Timings are not part of the map so that the same inputs give the same file.
  map.build["stats"].erase("timings");
  map.build["stats"].erase("total_seconds");
  map.validate("built map");
  return result;
}

}  // namespace semloc
