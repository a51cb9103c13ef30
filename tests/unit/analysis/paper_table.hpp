#pragma once
#include <array>
#include <cmath>
#include <vector>

#include "legtune/core/task.hpp"

// The kinetic Appendix table of Reznick, Best & Gregg (RMSE in N·m/kg, subjects AB01..AB10):
// "Walking: WALK" (individualized) and "Walking: LOO" rows per joint, as published. Its Average
// column is the mean of each row (0.104 / 0.108 / 0.113 and 0.189 / 0.132 / 0.163).

namespace legtune::analysis::paper {

inline const std::vector<double> kAnkleWalk = {0.091, 0.088, 0.120, 0.141, 0.142,
                                               0.098, 0.064, 0.101, 0.121, 0.077};
inline const std::vector<double> kAnkleLoo = {0.244, 0.115, 0.199, 0.224, 0.299,
                                              0.125, 0.081, 0.112, 0.210, 0.279};
inline const std::vector<double> kKneeWalk = {0.114, 0.102, 0.135, 0.093, 0.108,
                                              0.082, 0.080, 0.129, 0.127, 0.106};
inline const std::vector<double> kKneeLoo = {0.185, 0.111, 0.145, 0.138, 0.152,
                                             0.140, 0.078, 0.134, 0.143, 0.093};
inline const std::vector<double> kHipWalk = {0.142, 0.098, 0.158, 0.089, 0.140,
                                             0.107, 0.080, 0.102, 0.125, 0.091};
inline const std::vector<double> kHipLoo = {0.136, 0.136, 0.186, 0.113, 0.254,
                                            0.136, 0.078, 0.179, 0.200, 0.213};

/// One joint's two rows.
struct JointRows {
  Joint joint;
  const std::vector<double>* walk;
  const std::vector<double>* loo;
};
inline const std::array<JointRows, 3> kJoints = {{{Joint::kAnkle, &kAnkleWalk, &kAnkleLoo},
                                                  {Joint::kKnee, &kKneeWalk, &kKneeLoo},
                                                  {Joint::kHip, &kHipWalk, &kHipLoo}}};

inline double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

/// Sample standard deviation over the mean.
inline double coefficient_of_variation(const std::vector<double>& v) {
  const double m = mean(v);
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1)) / m;
}

}  // namespace legtune::analysis::paper
