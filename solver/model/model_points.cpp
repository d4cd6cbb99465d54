#include <Eigen/Geometry>
#include <numbers>

#include "solver/model/internal/model_parts.hpp"

namespace vivfarm::model {
namespace {

// The global position of a point on a body: the body-frame position rotated by roll, pitch,
// yaw (deg) and translated. Only fixed (or coupled, held) bodies are simulated.
Expected<Vec3> on_body(const deck::Deck& deck, const deck::Point& p) {
  const deck::Body* body = nullptr;
  for (const auto& b : deck.bodies)
    if (b.id == p.body_id) body = &b;
  if (!body)
    return Error{where(p.loc) + ": point " + std::to_string(p.id) + " is attached to body " +
                 std::to_string(p.body_id) + ", which the deck does not define"};
  // A coupled body has no host program to move it: it is held at its deck pose.
  if (body->attachment != deck::Attachment::Fixed && body->attachment != deck::Attachment::Coupled)
    return Error{where(body->loc) + ": only fixed (or coupled, held) bodies are simulated (body " +
                 std::to_string(body->id) + ")"};
  const double d2r = std::numbers::pi / 180;
  const auto& ps = body->pose;
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(ps[5] * d2r, Vec3::UnitZ()) * Eigen::AngleAxisd(ps[4] * d2r, Vec3::UnitY()) *
       Eigen::AngleAxisd(ps[3] * d2r, Vec3::UnitX()))
          .toRotationMatrix();
  return Vec3(Vec3(ps[0], ps[1], ps[2]) + R * to_vec(p.pos));
}

}  // namespace

Status add_points(const deck::Deck& deck, Model& m, DeckIndex& index) {
  for (const auto& p : deck.points) {
    PointModel pm;
    pm.deck_id = p.id;
    if (p.attachment == deck::Attachment::Free) {
      pm.free = true;
    } else if (p.attachment == deck::Attachment::Body) {
      auto r0 = on_body(deck, p);
      if (!r0) return r0.error();
      pm.r0 = *r0;
    } else if (p.attachment != deck::Attachment::Fixed && p.attachment != deck::Attachment::Coupled) {
      return Error{where(p.loc) + ": point " + std::to_string(p.id) +
                   ": only Fixed, Free, Coupled (held) and body points are simulated"};
    }
    if (p.attachment != deck::Attachment::Body) pm.r0 = to_vec(p.pos);
    pm.mass = p.mass;
    pm.volume = p.volume;
    pm.CdA = p.CdA;
    pm.Ca = p.Ca;
    index.point[p.id] = static_cast<int>(m.points.size());
    m.points.push_back(pm);
  }
  return ok_status();
}

}  // namespace vivfarm::model
