#pragma once
// Bringing a drifted rotation matrix back onto SO(3).

#include "imud/fusion/rotation.hpp"

namespace imud::fusion {

/// The lecture's Gram-Schmidt: keep column 0's direction, make column 1 orthogonal to it, and take
/// column 2 = c0 × c1 so the result is right-handed. Biased toward column 0.
Mat3 gram_schmidt(const Mat3& M);

/// The rotation nearest to M in the Frobenius norm (the orthogonal polar factor, by SVD, with the
/// determinant forced to +1). Treats all columns alike.
Mat3 nearest_rotation(const Mat3& M);

/// ‖MᵀM − I‖_F: how far M is from orthonormal.
double orthonormality_error(const Mat3& M);

}  // namespace imud::fusion
