#pragma once
// What the 9-ary walks (nine_packet.h, and the single walks) ask of a layout: where a
// family's centres come from. flake-wide reads them from its stored families, flake-procedural
// places them during the walk; the walks are written once over this shape.
//
// A family source S has:
//   using Id = ...;                 the sphere id type (32 bits stored, 64 placed)
//   using Node = ...;               what a pending stack entry carries to find its family
//   static constexpr int kMaxLevel; the deepest flake it takes (sizes the stacks)
//   int level() const;
//   const Depth& depth(int d) const;  radius, radius_sq, bound_sq, reach, id_step,
//                                      inverse_radius of the spheres at depth d
//   glm::vec3 root_center() const;
//   Node root() const;                 the root, whose family is depth 1
//   Family open(const Node& n, int depth);  the children of node n (at `depth`), with
//       void centres(int c, Floats<W>& x, Floats<W>& y, Floats<W>& z) const
//           register c of the 9 float centres (lanes past child 8 are ignored),
//       glm::vec3 centre(int j) const;   Id first_id;   Node child(int j) const;
//   void prefetch(const Node& n) const;  a hint that n's family is visited soon
// A source may hold state across open() calls of one walk (flake-procedural keeps the
// placed family of every depth): the walks open each node once, depth first.
//
// Per-ISA code is not needed here: this file only documents the shape.
