#pragma once
#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "legtune/core/gait_model.hpp"
#include "legtune/core/task.hpp"

// The pieces of a controller model that are fitted separately, and sets of them ("dirty flags").
// A tuning parameter's row in tuning::kParameters names the pieces its change dirties; the session
// re-solves exactly those (GaitModelFitter::solve), as OSQP's update functions say what may change
// without a new setup.

namespace legtune::fit {

/// In the order a regeneration reports them.
enum class ModelPiece : std::uint8_t {
  kAnkleStance,    ///< the ankle stance impedance fits of every walking task
  kKneeStance,     ///< the knee stance impedance fits of every walking task
  kKneeSwing,      ///< the knee kinematic (swing) model
  kAnkleSwing,     ///< the ankle kinematic (swing) model
  kKneeSitStand,   ///< the knee sit-stand impedance fit
  kAnkleSitStand,  ///< the ankle sit-stand impedance fit
};
inline constexpr std::array<ModelPiece, 6> kModelPieces = {
    ModelPiece::kAnkleStance, ModelPiece::kKneeStance,   ModelPiece::kKneeSwing,
    ModelPiece::kAnkleSwing,  ModelPiece::kKneeSitStand, ModelPiece::kAnkleSitStand};

/// "ankle stance", "knee swing", "knee sit-stand", ...
constexpr std::string_view piece_name(ModelPiece piece) {
  constexpr std::array<std::string_view, 6> names = {"ankle stance", "knee stance",
                                                     "knee swing",   "ankle swing",
                                                     "knee sit-stand", "ankle sit-stand"};
  return names[static_cast<std::size_t>(piece)];
}

/// The prosthesis joint a piece belongs to.
constexpr Joint piece_joint(ModelPiece piece) {
  return piece == ModelPiece::kKneeStance || piece == ModelPiece::kKneeSwing ||
                 piece == ModelPiece::kKneeSitStand
             ? Joint::kKnee
             : Joint::kAnkle;
}

/// The activity whose model a piece belongs to.
constexpr ModelActivity piece_activity(ModelPiece piece) {
  return piece == ModelPiece::kKneeSitStand || piece == ModelPiece::kAnkleSitStand
             ? ModelActivity::kSitStand
             : ModelActivity::kWalking;
}

/// A set of model pieces.
class PieceSet {
 public:
  constexpr PieceSet() = default;
  constexpr PieceSet(std::initializer_list<ModelPiece> pieces) {
    for (ModelPiece p : pieces) add(p);
  }
  static constexpr PieceSet all() { return PieceSet(bit(kModelPieces.size()) - 1); }
  constexpr void add(ModelPiece p) { bits_ |= bit(static_cast<std::size_t>(p)); }
  constexpr bool contains(ModelPiece p) const {
    return (bits_ & bit(static_cast<std::size_t>(p))) != 0;
  }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr PieceSet& operator|=(PieceSet o) {
    bits_ |= o.bits_;
    return *this;
  }
  constexpr bool operator==(const PieceSet&) const = default;

 private:
  constexpr explicit PieceSet(std::uint32_t bits) : bits_(bits) {}
  static constexpr std::uint32_t bit(std::size_t i) { return std::uint32_t{1} << i; }
  std::uint32_t bits_ = 0;
};

/// The names of the pieces in `set`, in kModelPieces' order.
inline std::vector<std::string> piece_names(PieceSet set) {
  std::vector<std::string> names;
  for (ModelPiece piece : kModelPieces)
    if (set.contains(piece)) names.emplace_back(piece_name(piece));
  return names;
}

}  // namespace legtune::fit
