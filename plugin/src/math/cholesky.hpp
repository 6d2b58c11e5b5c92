#pragma once
// A small dense Cholesky solve, for the few coordinates of a hybrid-dynamics
// step (dynamics/torque_limit.hpp). No allocation: the caller owns the storage.
#include <cstddef>
#include <span>

namespace pdtrack {

// Solves A x = b in place (b becomes x) for a symmetric positive definite A,
// n x n row-major in the first n * n entries of `A` (overwritten by its
// lower Cholesky factor). Returns false, leaving both partly overwritten,
// when A is not positive definite (or holds a non-finite value).
bool cholesky_solve(std::span<double> A, std::span<double> b, std::size_t n);

}  // namespace pdtrack
