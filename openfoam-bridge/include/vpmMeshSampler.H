/*---------------------------------------------------------------------------*\
Class
    vpm::MeshSampler

Description
    The one C++ type the particle library calls: the CFD's remaining velocity u~ at
    points, which vpm::Solver::advance samples during the RK4 stages of the particles'
    step. Declared to Rust in openfoam-bridge/src/bridge.rs (its extern "C++" block),
    which the generated glue checks against this class at compile time; implemented by
    the split-velocity solvers (splitVelocity/particleSampler.C).

    An exception thrown by sample() reaches Rust as an error: the step is rejected and
    Solver::advance throws rust::Error.

\*---------------------------------------------------------------------------*/

#ifndef vpmMeshSampler_H
#define vpmMeshSampler_H

#include "rust/cxx.h"
#include <cstdint>

namespace vpm
{

class MeshSampler
{
public:

    //- Destructor
    virtual ~MeshSampler() = default;

    //- u~ [m/s] at the points (x, y) into u, v, and inside 1 where the point is in
    //  the mesh, 0 outside; all slices of the same length
    virtual void sample
    (
        rust::Slice<const double> x,
        rust::Slice<const double> y,
        rust::Slice<double> u,
        rust::Slice<double> v,
        rust::Slice<std::uint8_t> inside
    ) = 0;
};

} // End namespace vpm

#endif
