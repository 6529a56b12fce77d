// Loads a skeleton with the installed library and prints the elbow's world position at rest.
#include <cstdio>
#include <vector>

#include <posec/pipeline/compile.hpp>
#include <posec/model/fk.hpp>
#include <posec/version.hpp>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const posec::Skeleton skeleton = posec::load_skeleton(argv[1]);
  std::vector<posec::Affine> world(skeleton.joint_count());
  posec::evaluate_pose(skeleton, skeleton.rest_pose(), world);
  const auto elbow = *skeleton.find_joint("elbow");
  std::printf("posec %s: elbow at %.6f %.6f %.6f\n", posec::kVersion, world[elbow](0, 3),
              world[elbow](1, 3), world[elbow](2, 3));
  return 0;
}
