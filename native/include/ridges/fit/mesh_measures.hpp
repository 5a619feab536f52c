// What a triangle mesh says about the scale of its features before any field is made: its size,
// the length of its edges, and how far its vertices stray from a smooth surface (noise).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ridges/vec3.hpp"

namespace ridges {

struct MeshMeasures {
  double area = 0;
  double volume = 0;  // enclosed (closed meshes; its sign follows the winding)
  double median_edge = 0;
  // Rms vertex jitter: the umbrella operator of a curvature-like height (normal umbrella over the
  // squared edge length) times the squared edge, divided by its value for unit white noise on a
  // regular mesh (1.36). Smooth curvature cancels in it however the mesh is sampled; jitter
  // does not.
  // Added to it (in quadrature): what the Phong triangles between exact vertices leave unknown,
  // about e^2 k / 32.
  double noise = 0;
  // Rms of the mean curvature the umbrella heights give (each averaged over its ring, which
  // leaves smooth curvature and cuts jitter; what jitter is left taken off), over vertices off
  // the boundary.
  double mean_curvature = 0;
  // Whether the mesh encloses something (the caller knows; measure_mesh leaves it true).
  bool encloses = true;
  // A typical curvature: area / (3 |volume|), exact for a sphere, for a mesh that encloses
  // something; mean_curvature for one that does not (an open sheet: its volume about any point
  // means nothing, and a terrain symmetric about its centre has none at all).
  double typical_curvature() const;
};

MeshMeasures measure_mesh(const std::vector<Vec3>& vertices,
                          const std::vector<std::array<std::int32_t, 3>>& triangles);

}  // namespace ridges
