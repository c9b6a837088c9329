#!/usr/bin/env bash
# A semloc map from COLMAP's own SIFT (docs/RESULTS.md, "Issue 17 (second part)"): COLMAP
# extracts and matches SIFT on DATA/map_survey/gray (CPU), triangulates it from the survey's
# ground-truth poses, `semloc map from-colmap --database` imports it, and DATA/SEQUENCE's frames
# are localized against it. Usage:
#   bench/colmap_sift_map.sh DATA OUT [SEQUENCE (default td_yaw)]
# Needs colmap (Debian's) and python3; semloc from $SEMLOC (default build/bin/semloc).
set -euo pipefail
DATA=$(realpath "$1"); OUT=$2; SEQ=${3:-td_yaw}
SEMLOC=$(realpath "${SEMLOC:-build/bin/semloc}")
S=$DATA/map_survey
export QT_QPA_PLATFORM=offscreen
rm -rf "$OUT"; mkdir -p "$OUT/cin" "$OUT/cout"
cut -d' ' -f2 "$S/gray.txt" > "$OUT/list.txt"
# Intrinsics of the rectified images (fx fy cx cy, OpenCV's centres; COLMAP's are + 0.5) and
# their size (from the first PNG's header).
read -r FX FY CX CY < "$S/undistorted_calib.txt"
read -r W H < <(python3 -c "import struct,sys; d=open(sys.argv[1],'rb').read(24); print(*struct.unpack('>II', d[16:24]))" "$S/$(head -1 "$OUT/list.txt")")
CXC=$(python3 -c "print($CX + 0.5)"); CYC=$(python3 -c "print($CY + 0.5)")
/usr/bin/time -f "feature_extractor %e s %M KB" colmap feature_extractor \
  --database_path "$OUT/cdb.db" --image_path "$S" --image_list_path "$OUT/list.txt" \
  --ImageReader.single_camera 1 --ImageReader.camera_model PINHOLE \
  --ImageReader.camera_params "$FX,$FY,$CXC,$CYC" --SiftExtraction.use_gpu 0 \
  --SiftExtraction.num_threads 2 --SiftExtraction.max_num_features 2000 > "$OUT/extract.log" 2>&1
tail -1 "$OUT/extract.log"
/usr/bin/time -f "sequential_matcher %e s" colmap sequential_matcher --database_path "$OUT/cdb.db" \
  --SiftMatching.use_gpu 0 --SiftMatching.num_threads 2 --SequentialMatching.overlap 5 \
  --SequentialMatching.loop_detection 0 > "$OUT/match.log" 2>&1
tail -1 "$OUT/match.log"
# The known-pose model: the survey's camera-to-world ground truth as COLMAP's world-to-camera
# poses, under the database's image ids; no 2D points (COLMAP takes the database's) or points.
python3 - "$S" "$OUT" "$W" "$H" "$FX" "$FY" "$CXC" "$CYC" <<'PY'
import sqlite3, sys
S, OUT, W, H, FX, FY, CX, CY = sys.argv[1:]
db = sqlite3.connect(OUT + '/cdb.db')
ids = {n: (i, c) for i, n, c in db.execute('SELECT image_id, name, camera_id FROM images')}
gt = {}
for line in open(S + '/groundtruth.txt'):
    if line.strip() and not line.startswith('#'):
        t, *v = line.split()
        gt[t] = [float(x) for x in v]
def qmul(a, b):
    w1, x1, y1, z1 = a; w2, x2, y2, z2 = b
    return (w1*w2 - x1*x2 - y1*y2 - z1*z2, w1*x2 + x1*w2 + y1*z2 - z1*y2,
            w1*y2 - x1*z2 + y1*w2 + z1*x2, w1*z2 + x1*y2 - y1*x2 + z1*w2)
with open(OUT + '/cin/images.txt', 'w') as f:
    for line in open(S + '/gray.txt'):
        if not line.strip():
            continue
        t, name = line.split()
        tx, ty, tz, qx, qy, qz, qw = gt[t]
        q = (qw, -qx, -qy, -qz)  # world-to-camera rotation
        t_cw = qmul(qmul(q, (0, -tx, -ty, -tz)), (qw, qx, qy, qz))[1:]
        i, c = ids[name]
        f.write(f"{i} {q[0]!r} {q[1]!r} {q[2]!r} {q[3]!r} {t_cw[0]!r} {t_cw[1]!r} {t_cw[2]!r} {c} {name}\n\n")
cams = {c for _, c in ids.values()}
assert len(cams) == 1, cams
open(OUT + '/cin/cameras.txt', 'w').write(f"{cams.pop()} PINHOLE {W} {H} {FX} {FY} {CX} {CY}\n")
open(OUT + '/cin/points3D.txt', 'w').write("")
PY
/usr/bin/time -f "point_triangulator %e s" colmap point_triangulator --database_path "$OUT/cdb.db" \
  --image_path "$S" --input_path "$OUT/cin" --output_path "$OUT/cout" \
  --Mapper.ba_refine_focal_length 0 --Mapper.ba_refine_principal_point 0 \
  --Mapper.ba_refine_extra_params 0 > "$OUT/tri.log" 2>&1
tail -1 "$OUT/tri.log"
colmap model_analyzer --path "$OUT/cout" 2>&1 | tail -6
"$SEMLOC" map from-colmap "$OUT/cout" --database "$OUT/cdb.db" -o "$OUT/colmap_sift.map"
"$SEMLOC" localize --map "$OUT/colmap_sift.map" --sequence "$DATA/$SEQ" --mode baseline \
  --out "$OUT/localize_$SEQ" | tail -3
