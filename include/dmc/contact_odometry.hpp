// Contact odometry (beyond the paper): where the robot's root is, from where its own sensing saw each
// contact put down, rather than from where the plan meant to put it.
//
// The online system anchors its root estimate on the planned contact positions (the controller works in
// the plan's frame, so the measured and the reference ZMP compare). That estimate cannot see how far the
// robot really moved: a hand that lands 1 cm off its plan, or a thigh that lands where the body really is,
// is taken to be where the plan says. The odometry instead remembers each contact's position at its
// touchdown, expressed in its own frame (the plan's world at the start), and places the root so that the
// closed contacts sit at those remembered positions (their mean offset). A contact that closes is anchored
// where the estimate puts it at that instant; when no anchored contact is closed the offset is held.
//
// Frame: offset() is added to a root position estimated in the plan's frame to give it in the odometry's.
// What it cannot see: a planted contact that slides (it stays anchored where it touched down), and errors
// that move the body and its kinematics alike (a joint offset, a tilt).
#pragma once

#include "spatial.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace dmc {

class ContactOdometry {
 public:
  explicit ContactOdometry(std::size_t contacts)
      : anchor_(contacts, Vec3::Zero()), anchored_(contacts, 0), touched_(contacts, 0) {}

  std::size_t size() const { return anchored_.size(); }

  /// Forgets every anchor; the odometry frame becomes the estimate's again.
  void reset() {
    std::fill(anchored_.begin(), anchored_.end(), 0);
    std::fill(touched_.begin(), touched_.end(), 0);
    offset_.setZero();
  }

  /// One period. position(k): contact k's position (world, m) at the current root estimate; closed(k): it
  /// carries load now. Opened contacts drop their anchor; the offset becomes the mean of (anchor - position)
  /// over the anchored closed contacts (kept when there are none); newly closed contacts are anchored at
  /// position + offset. No allocation.
  template <class Position, class Closed>
  void update(Position position, Closed closed) {
    for (std::size_t k = 0; k < anchored_.size(); ++k)
      if (!closed(k)) anchored_[k] = 0;
    offset_ = meanOffset(position, anchored_.size());
    for (std::size_t k = 0; k < anchored_.size(); ++k)
      if (closed(k) && !anchored_[k]) {
        anchor_[k] = position(k) + offset_;
        anchored_[k] = touched_[k] = 1;
      }
  }

  /// Add to the estimated root position (plan frame) for the odometry's (m).
  const Vec3& offset() const { return offset_; }

  /// The offset the anchored contacts other than k give at the current positions (position(j), as in
  /// update(); the anchors of the last update), offset() when there are none. What to judge contact k by:
  /// k's own anchor pulls the mean towards k, so a lifted k would see only part of its lift.
  template <class Position>
  Vec3 offsetWithout(std::size_t k, Position position) const {
    return meanOffset(position, k);
  }
  bool anchored(std::size_t k) const { return anchored_.at(k) != 0; }
  /// Contact k has touched down since reset() (its anchor is its last touchdown, kept after it opens).
  bool touched(std::size_t k) const { return touched_.at(k) != 0; }
  /// Contact k's last touchdown position (odometry frame, m): where it is while anchored(k), where the
  /// surface it left is after it opened; meaningful once touched(k).
  const Vec3& anchor(std::size_t k) const { return anchor_.at(k); }

 private:
  /// The mean of (anchor - position) over the anchored contacts but `skip` (size(): none skipped);
  /// offset_ when there are none.
  template <class Position>
  Vec3 meanOffset(Position position, std::size_t skip) const {
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (std::size_t j = 0; j < anchored_.size(); ++j)
      if (j != skip && anchored_[j]) {
        sum += anchor_[j] - position(j);
        ++n;
      }
    return n ? Vec3(sum / n) : offset_;
  }

  std::vector<Vec3> anchor_;
  std::vector<char> anchored_, touched_;
  Vec3 offset_ = Vec3::Zero();
};

}  // namespace dmc
