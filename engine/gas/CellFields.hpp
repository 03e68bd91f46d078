#pragma once
// Cell and face fields of the gas solver as structs of arrays: a vector field is an n x 3 column-major
// Eigen matrix, so each Cartesian component is one contiguous array (what the per-component linear
// solves and the vectorised loops want).
#include <Eigen/Core>

namespace cgdem::gas {

using Vec3 = Eigen::Vector3d;
using ScalarField = Eigen::VectorXd;
using VectorField = Eigen::Matrix<double, Eigen::Dynamic, 3>;

} // namespace cgdem::gas
