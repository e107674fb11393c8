#pragma once
// The vehicle interface of the closed loop: whatever models the car (the single-track model
// of vehicle.h today, a full vehicle on ODE next) takes the rack's pinion angle and a speed
// command and returns the car's motion and the steering loads in VehicleOutput (vehicle.h,
// frames and signs there). The engine holds a VehicleModel, never a concrete model.

#include <string_view>

#include "steerfeel/plant/vehicle.h"

namespace steerfeel::plant {

class VehicleModel {
 public:
  virtual ~VehicleModel() = default;

  /// Advances by dt_s. Never throws, never allocates; a non-finite input or dt is flagged in
  /// VehicleOutput::status and leaves the state untouched.
  virtual const VehicleOutput& Step(const VehicleInput& in, double dt_s) = 0;
  /// Back to the origin, heading 0, road wheels at `road_wheel_angle_rad`, moving straight at
  /// `speed_mps` (what output().speed_mps reports until the first Step()).
  virtual void Reset(double road_wheel_angle_rad, double speed_mps) = 0;
  virtual const VehicleOutput& output() const = 0;
  /// Pinion angle per road-wheel angle (> 0).
  virtual double steering_gear_ratio() const = 0;
  /// The scenario's name of the model (`vehicle: {model: ...}`).
  virtual std::string_view model_name() const = 0;
};

/// The single-track model of vehicle.h behind the interface.
class SingleTrackVehicleModel final : public VehicleModel {
 public:
  /// @throws std::invalid_argument if `params` fails VehicleParams::Validate().
  explicit SingleTrackVehicleModel(const VehicleParams& params) : v_(params) {}
  const VehicleOutput& Step(const VehicleInput& in, double dt_s) override {
    return v_.Step(in, dt_s);
  }
  void Reset(double road_wheel_angle_rad, double speed_mps) override {
    v_.Reset(road_wheel_angle_rad, speed_mps);
  }
  const VehicleOutput& output() const override { return v_.output(); }
  double steering_gear_ratio() const override { return v_.params().steering_gear_ratio; }
  std::string_view model_name() const override { return "single_track"; }
  const SingleTrackVehicle& model() const { return v_; }

 private:
  SingleTrackVehicle v_;
};

}  // namespace steerfeel::plant
