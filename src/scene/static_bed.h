// StaticBed: the charge at rest at the bottom of the mill (the paper's assumption 1 and Eq. (1)).
// Balls and coal are accounted by bulk (voids included) volume; coal is stacked on top of the balls.
#pragma once

namespace millsim {

struct Scene;

/// Bulk volumes and the static bed of the full mill for one fill level.
struct StaticBed {
  double mill_volume_m3 = 0;  ///< pi R^2 L. m^3
  double ball_bulk_m3 = 0;    ///< bulk volume of the ball load. m^3
  double coal_bulk_m3 = 0;    ///< bulk volume of the coal, fill * (V_mill - V_ball). m^3
  double area_m2 = 0;         ///< cross-section of the bed, (V_ball + V_coal) / L. m^2
  double area_fraction = 0;   ///< bed cross-section / pi R^2. 1
  double height_m = 0;        ///< bed height CH above the lowest shell point C. m
  double surface_z_m = 0;     ///< height of the bed surface AE, z = h - R (mill centre at z = 0). m
};

/// Area of the circular segment of height h (0 <= h <= 2R) of a circle of radius R. m^2
double segment_area(double radius_m, double height_m);

/// Height of the circular segment of a circle of radius R that has the given area (bisection). m
double segment_height(double radius_m, double area_m2);

/// Static bed of a mill of radius R and length L holding the given bulk volumes.
StaticBed static_bed(double radius_m, double length_m, double ball_bulk_m3, double coal_bulk_m3);

/// Static bed of the scene's mill and ball load at the given fill level (fraction, Eq. (1)).
StaticBed static_bed_at_fill(const Scene& scene, double fill_fraction);

/// Largest fill level (fraction) whose static bed surface stays at or below the mill axis.
double max_fill_below_axis(const Scene& scene);

}  // namespace millsim
