#pragma once
// Test-track geometry for the path-following driver (thesis 6.6): a polyline centreline in the
// world frame (x east, y north, metres; headings counter-clockwise from +x, radians).
//
// The thesis names two tracks but gives no geometry; the two built in here (MakeLongTrack,
// MakeShortTrack, and the same points in config/tracks/*.csv) are assumptions, described in
// docs/plant-driver.md.
//
// All queries are const and allocation-free (binary search on the cumulative arc length and
// a bounded local search for the closest point), so they can be called in the real-time step.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace steerfeel::plant {

/// One piece of a track described as "turtle" commands: a straight of length_m (turn_rad = 0)
/// or a circular arc of radius_m turning by turn_rad (+ = left / counter-clockwise).
struct TrackSegment {
  double length_m = 0.0;  ///< arc length of the piece, > 0
  double turn_rad = 0.0;  ///< heading change over the piece; 0 for a straight

  static TrackSegment Straight(double length_m) { return {length_m, 0.0}; }
  /// Arc of radius_m (> 0) turning by angle_rad (+ = left).
  static TrackSegment Arc(double radius_m, double angle_rad);
};

class Track {
 public:
  /// Result of a closest-point query.
  struct ClosestPoint {
    Eigen::Vector2d point_m{0.0, 0.0};  ///< foot point on the centreline
    double s_m = 0.0;                   ///< arc length of the foot point, in [0, length_m()]
    double distance_m = 0.0;            ///< |query − foot point|, >= 0
    /// Signed lateral offset of the query point: + = left of the direction of travel.
    double lateral_offset_m = 0.0;
    std::size_t segment = 0;  ///< index of the segment (vertex i → i+1) holding the foot point
  };

  /// @param points_m centreline vertices in driving order. For a closed track the last vertex
  ///        connects back to the first; a final vertex equal to the first is dropped.
  /// @throws std::invalid_argument if there are fewer than 2 (open) / 3 (closed) vertices, a
  ///         coordinate is not finite, or two consecutive vertices coincide (< 1e-9 m apart).
  Track(std::vector<Eigen::Vector2d> points_m, bool closed);

  /// Loads a CSV file of "x_m,y_m" rows. An optional first row "x_m,y_m" is a header; blank
  /// lines and lines starting with '#' are skipped.
  /// @throws std::runtime_error if the file cannot be opened.
  /// @throws std::invalid_argument naming file and line for a malformed row, and for the
  ///         geometric rules of the constructor.
  static Track FromCsv(const std::string& path, bool closed = true);

  /// Builds a track by walking the segments from a start pose, with vertices every
  /// spacing_m at most (each segment is split into ceil(length / spacing) equal steps).
  /// @throws std::invalid_argument if spacing_m <= 0, a segment has length_m <= 0 or a
  ///         non-finite value, or (closed) the walk does not end within 1e-6 m of the start.
  static Track FromSegments(std::span<const TrackSegment> segments, double spacing_m,
                            bool closed, const Eigen::Vector2d& start_m = {0.0, 0.0},
                            double start_heading_rad = 0.0);

  bool closed() const { return closed_; }
  std::size_t num_points() const { return points_.size(); }
  const Eigen::Vector2d& point(std::size_t i) const { return points_[i]; }
  /// Arc length from vertex 0 to vertex i.
  double arc_length_at_vertex(std::size_t i) const { return s_[i]; }
  /// Total centreline length (including the closing segment of a closed track).
  double length_m() const { return s_.back(); }

  /// Maps any arc length onto the track: wrapped into [0, length) if closed, clamped to
  /// [0, length] if open.
  double wrap_s(double s_m) const;
  /// A segment index to start the search for the segment holding an arc length from: any
  /// value gives the same answer (a segment at or a little before the answer makes it cheap).
  static constexpr std::size_t kNoSegmentHint = static_cast<std::size_t>(-1);

  /// Point at arc length s_m (wrapped / clamped as wrap_s). segment_hint: see kNoSegmentHint.
  Eigen::Vector2d point_at(double s_m, std::size_t segment_hint = kNoSegmentHint) const;
  /// Heading of the segment holding s_m, rad in (−π, π].
  double heading_at(double s_m) const;
  /// Signed curvature at s_m, 1/m (+ = turning left): the Menger curvature (circle through a
  /// vertex and its two neighbours) of the vertices, linearly interpolated between them. Open
  /// tracks have zero curvature at their end vertices. Exact (1/R) for points on a circle.
  double curvature_at(double s_m) const;
  /// Signed curvature at vertex i, 1/m.
  double vertex_curvature(std::size_t i) const { return kappa_[i]; }
  /// Sum of the signed turning angles at the vertices, rad (2π for a simple counter-clockwise
  /// closed loop, −2π clockwise).
  double total_heading_change_rad() const;

  /// Global closest point (all segments).
  ClosestPoint closest(const Eigen::Vector2d& p_m) const;
  /// Closest point among the segments overlapping [s_hint − window, s_hint + window]
  /// (wrapping on a closed track). Cost grows with the window, not the track.
  /// segment_hint (see kNoSegmentHint), e.g. the segment of the previous closest point,
  /// only makes finding the segment of s_hint_m cheaper.
  ClosestPoint closest_near(const Eigen::Vector2d& p_m, double s_hint_m, double window_m,
                            std::size_t segment_hint = kNoSegmentHint) const;
  /// Point lookahead_m further along the centreline from arc length s_m.
  Eigen::Vector2d lookahead_point(double s_m, double lookahead_m,
                                  std::size_t segment_hint = kNoSegmentHint) const {
    return point_at(s_m + lookahead_m, segment_hint);
  }

 private:
  std::size_t num_segments() const { return closed_ ? points_.size() : points_.size() - 1; }
  std::size_t segment_of(double s_wrapped_m) const;
  // segment_of(s_wrapped_m), found by walking forward from `hint` when s lies at or a few
  // segments past it (the binary search otherwise).
  std::size_t segment_of(double s_wrapped_m, std::size_t hint) const;
  void project_on_segment(const Eigen::Vector2d& p_m, std::size_t seg, ClosestPoint& best) const;

  std::vector<Eigen::Vector2d> points_;
  std::vector<double> s_;      // cumulative arc length at vertices, plus the closing vertex
  std::vector<double> kappa_;  // Menger curvature per vertex
  // Per segment i, from vertex i to the next: its vector and that vector's squared length
  // (what project_on_segment needs, computed once).
  std::vector<Eigen::Vector2d> seg_d_;
  std::vector<double> seg_len2_;
  bool closed_ = true;
};

/// The long test track (thesis 6.6, driven at ~60 km/h): assumption, see docs/plant-driver.md.
/// Closed, counter-clockwise, about 1.42 km, seven curves of radius 40-100 m, two of them to
/// the right.
Track MakeLongTrack(double spacing_m = 1.0);

/// The short test track (thesis 6.6, driven at ~10 km/h): assumption, see docs/plant-driver.md.
/// Closed, counter-clockwise 30 m × 20 m rectangle of straights joined by four 90° corners of
/// radius 6 m.
Track MakeShortTrack(double spacing_m = 0.25);

}  // namespace steerfeel::plant
