# The worst frame-to-frame turn of a joint in a fitted clip beyond the same joint's turn in the
# source: "EXCESS JOINT at frame F" (degrees). Both inputs are world-matrix CSVs (posec compile's
# matrices form) of the same joints, the source first. Frames where the source itself jumps (some
# joint turns more than `limit` degrees in one frame: a cut, a glitch, a T-pose before the take)
# are not compared: nothing there is continuous to follow.
# usage: awk -F, -v limit=30 -f ik_rotation_jumps.awk SOURCE.csv FIT.csv
# The angle between two rotations, each as nine numbers: acos((trace(AᵀB) − 1) / 2).
function ang(a, b,   t, c, q) {
  split(a, x, " "); split(b, y, " ")
  t = 0; for (q = 1; q <= 9; ++q) t += x[q] * y[q]
  c = (t - 1) / 2; if (c > 1) c = 1; if (c < -1) c = -1
  return atan2(sqrt(1 - c * c), c) * 57.29577951308232
}
# The row's 3×3 with its columns made unit (a frame that scales keeps its axes).
function rot(   s, c, r, n) {
  s = ""
  for (c = 0; c < 3; ++c) { n = 0; for (r = 0; r < 3; ++r) n += $(4 + r * 4 + c) ^ 2; col[c] = sqrt(n) }
  for (r = 0; r < 3; ++r) for (c = 0; c < 3; ++c) s = s " " ($(4 + r * 4 + c) / (col[c] > 0 ? col[c] : 1))
  return s
}
FNR == 1 { next }
NR == FNR { R[$1, $3] = rot(); if ($1 > 0) { d = ang(R[$1 - 1, $3], R[$1, $3]); ds[$1, $3] = d; if (d > jump[$1]) jump[$1] = d }; next }
{ F[$1, $3] = rot(); if ($1 > 0 && jump[$1] <= limit) { df = ang(F[$1 - 1, $3], F[$1, $3]); e = df - ds[$1, $3]; if (e > worst) { worst = e; where = $3 " at frame " $1 } } }
END { printf "%.6g %s\n", worst, where }
