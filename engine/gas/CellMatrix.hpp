#pragma once
// Sparse matrix of a cell-centred finite-volume equation: one row per cell, one off-diagonal entry per
// internal face on each side (OpenFOAM's lduMatrix). Face coefficients are assembled per face (the
// natural FV loop) and scattered once into a CSR layout built from the mesh, so that products run as
// independent rows (parallel and deterministic) with contiguous column access.
#include <memory>
#include <vector>

#include "engine/gas/CellFields.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::gas {

using mesh::Index;

// CSR structure of the cell graph: row c lists the cells sharing an internal face with c, in the order of
// the cell's faces. Built once per mesh.
struct MatrixPattern {
    std::vector<Index> rowStart;       // nCells + 1
    std::vector<Index> column;         // neighbour cell of each entry
    std::vector<Index> face;           // internal face of each entry
    std::vector<char> ownerRow;        // 1: the row's cell owns the face
    // For each internal face, the entry in the owner's row and the entry in the neighbour's row.
    std::vector<Index> ownerEntry, neighbourEntry;

    static std::shared_ptr<const MatrixPattern> fromMesh(const mesh::Mesh& mesh);
    Index rows() const { return static_cast<Index>(rowStart.size()) - 1; }
    std::size_t memoryBytes() const;
};

struct CellMatrix {
    std::shared_ptr<const MatrixPattern> pattern;
    ScalarField diagonal;
    std::vector<double> offDiagonal;   // per CSR entry: coefficient of `column` in the row's equation

    explicit CellMatrix(std::shared_ptr<const MatrixPattern> pattern);
    Index rows() const { return pattern->rows(); }
    // Sets the off-diagonal entries of every internal face f: the coefficient of the neighbour's value in
    // the owner's row (ownerRow[f]) and of the owner's value in the neighbour's row (neighbourRow[f]).
    void setOffDiagonal(const std::vector<double>& ownerRowCoefficient, const std::vector<double>& neighbourRowCoefficient);
    // y = A x
    void multiply(const double* x, double* y) const;
    // y = sum of the off-diagonal terms of each row times x (OpenFOAM's "H" operator without the source)
    void multiplyOffDiagonal(const double* x, double* y) const;
    std::size_t memoryBytes() const;
};

} // namespace cgdem::gas
