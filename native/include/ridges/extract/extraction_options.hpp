// Parameters of an extraction. Every length is relative to the domain diagonal, so defaults work
// for any scale. Their allowed ranges are in run/settings.hpp (one table for every front end).
#pragma once

#include <memory>

namespace ridges {

class InputProximity;  // input_proximity.hpp

struct ExtractionOptions {
  bool max_ridges = true;  // trace ridges of k1
  bool min_ridges = true;  // trace ridges of k2
  // Every output point has residual |phi| / |grad_S phi| / diagonal below this.
  double tolerance = 1e-6;
  // Largest step along a ridge (0: automatic, the smaller of size / 150 and two knot spans, where
  // size is the diagonal, or 3 times the surface's extent when that is smaller).
  double max_step = 0;
  // Largest turning of the ridge tangent per step, radians: bounds the polyline's chord error.
  double max_turn = 0.03;
  // Spacing of the seed sampling (0: automatic, size / 96 or one knot span if smaller).
  double seed_spacing = 0;
  // Ridges shorter than this (fraction of the diagonal) or weaker than min_strength are dropped.
  double min_length = 0;
  double min_strength = 0;
  // Where both |k1| and |k2| are below this (in units of 1 / diagonal) the surface counts as
  // flat: planar faces of CAD parts and meshes, where curvature directions are noise. No seeds
  // or umbilics are taken there and ridges end there ("degenerate"). 0 disables; front ends use
  // the source's suggestion (LoadedSource::flat_curvature) unless the user sets it.
  double flat_curvature = 0;
  // The source's sampling, for confidence.hpp: position noise of the surface and the feature
  // scale its field was made for, both in field units (0: an exact surface, confidence 1).
  double noise = 0;
  double feature_scale = 0;
  // Noise of |grad_S phi| (field units), when the source knows it (volumes: their voxels'
  // noise through the B-spline's fourth derivatives); 0: from noise and feature_scale.
  double slope_noise = 0;
  // The spacing of the samples whose white noise `noise` is (a mesh's median edge, a cloud's
  // point spacing): a fit at a feature scale of many spacings averages it (confidence.hpp).
  // 0: all of it is kept.
  double sample_spacing = 0;
  // Where the input lies, for fields fitted to it (LoadedSource::input): ridge points and
  // umbilics farther from it have confidence 0 (confidence.hpp). Null: the whole surface is the
  // input's.
  std::shared_ptr<const InputProximity> input;
  // Ridges and umbilics below this confidence (0..1) are dropped. 0 keeps everything.
  double min_confidence = 0;
  // Umbilics below this confidence against the noise (ConfidenceModel::umbilic_confidence: one
  // off the input counts as on it here) neither end ridges nor start them (they are reported,
  // with their confidence, for min_confidence to keep or drop): what the noise makes cut true
  // crests where they pass (the CT head's 17,930 umbilics, 95 % of them below 0.5, cut its
  // crests into pieces 5.6 mm long, median). Exact surfaces' umbilics have confidence 1. 0:
  // every umbilic ends the ridges that reach it.
  double ending_umbilic_confidence = 0.5;
  // Seeds whose point confidence is below this start no ridge (a ridge shown is above the
  // filter on average, so it has points above half of it, and seeds there); < 0: half of
  // min_confidence. A caller that keeps everything for a filter of its own (the add-on's live
  // one: min_confidence 0) sets half of what it shows: the CT head traced 83,962 ridges in 57 s
  // for it, against the CLI's 10,491 in 12 s.
  double seed_confidence = -1;
  int max_points_per_ridge = 200000;
  int threads = 0;  // 0: all cores
};

}  // namespace ridges
