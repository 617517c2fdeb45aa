// The contact law (seed Eq. 4-5, docs/physics.md), stateless: the scalar pair pass, the wall
// pass and the vectorised pair pass all evaluate it through these headers, so each expression is
// written once. Pieces: coefficients.hpp (k_n, c_n, k_s, c_s from the material and the two
// partners), geometry.hpp (minimum image, normal, overlap, arms, contact-point velocity, force
// and torque on a grain), normal.hpp (normal spring-dashpot), tangential.hpp (history rotation,
// Coulomb cap), bond.hpp (the bond's breaking test). lane.hpp says how they are compiled.
#pragma once

#include "dem/contact/bond.hpp"
#include "dem/contact/coefficients.hpp"
#include "dem/contact/geometry.hpp"
#include "dem/contact/normal.hpp"
#include "dem/contact/tangential.hpp"
