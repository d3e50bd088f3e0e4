/*---------------------------------------------------------------------------*\
Class
    Foam::particleSampler

Description
    The sampler the particle library calls during the advance (vpm::MeshSampler):
    the finite-volume velocity u~ at the particles (Eq. 7's external velocity),
    interpolated from the cell centres and the mesh points (volPointInterpolation),
    continuous across the faces, in the mid-plane z of the 2D mesh.

    It computes what interpolationCellPoint::interpolate(pt, celli) does
    (cellPointWeight: the first of the cell's tetrahedra that holds the point, else the
    nearest; the barycentric mix of the cell value and the tetrahedron's three point
    values), with the tetrahedra of every cell decomposed once rather than at each
    call, and tries first the cell and tetrahedron that held the same particle at the
    previous sample: a particle moves a fraction of a cell per RK stage. (The per-call
    decomposition and search were a third of the sampling, and the sampling half of
    the library's time on the BVI.)

    Interpolated through the mesh points, not reconstructed linearly in each cell
    (cell value plus gradient): that jumps at every face, and a core a cell or two
    wide samples the jumps as a spurious strain. Continuous interpolation took the L2
    after 50 core radii from 0.062 to 0.049 (compressible vortex), 0.021 to 0.014
    (convected vortex) and the BVI lift error from 0.0235 to 0.0211 (docs/coupling.md,
    "Time levels").

    In a parallel run every rank holds every particle and samples those in its own
    cells; the lowest rank that holds a particle gives its u~ to all (a particle on a
    processor face is in the cells of both sides), so that every rank moves the
    particles alike and a particle that leaves one rank's cells is found on another's.
    The reductions run on the library's worker thread, one at a time, while the
    solver's thread waits in the library call (MPI_THREAD_SERIALIZED use; Debian's
    Open MPI does not tell it from the THREAD_SINGLE that OpenFOAM asks for).

SourceFiles
    particleSampler.C

\*---------------------------------------------------------------------------*/

#ifndef particleSampler_H
#define particleSampler_H

#include "fvCFD.H"
#include "meshSearch.H"
#include "tetIndices.H"
#include "pointFields.H"
#include <vector>
#include "vpm_bridge/src/bridge.rs.h"

namespace Foam
{

class particleSampler
:
    public vpm::MeshSampler
{
    // Private data

        const fvMesh& mesh_;

        //- The cell search for particles whose last cell no longer holds them
        meshSearch search_;

        //- Every cell's tetrahedra (polyMeshTetDecomposition::cellTetIndices;
        //  the mesh is static, so once)
        List<List<tetIndices>> cellTets_;

        //- The cell and tetrahedron that held each particle at the last sample
        std::vector<label> cell_;
        std::vector<label> tet_;

        //- The mesh's mid-plane, where the 2D particles are sampled, and this
        //  rank's bounds (a point outside is in none of its cells)
        scalar z_;
        boundBox bounds_;

        //- The velocity sampled (setVelocity) and its values at the mesh points
        const volVectorField* Ut_;
        autoPtr<pointVectorField> Utp_;

        //- Time spent sampling since setVelocity [s]
        double seconds_;


    // Private Member Functions

        //- The weights of the point in tetrahedron tetIs of cell celli, if it
        //  holds it
        bool holds
        (
            const tetIndices& tetIs,
            const point& pt,
            const label celli,
            barycentric& w
        ) const;

        //- cellPointWeight::findTetrahedron with the cached decomposition
        label findTet(const point& pt, const label celli, barycentric& w) const;

        //- Parallel: each particle's u~ from the lowest rank that holds it, on
        //  every rank (inside: held by any)
        static void combineRanks
        (
            rust::Slice<double> u,
            rust::Slice<double> v,
            rust::Slice<std::uint8_t> inside
        );


public:

    // Constructors

        //- The search and the tetrahedra of a (static) mesh
        explicit particleSampler(const fvMesh& mesh);

        particleSampler(const particleSampler&) = delete;
        void operator=(const particleSampler&) = delete;


    // Member Functions

        //- Sample Ut (u~, or the velocity of the particles' u~) until
        //  clearVelocity; the sampling time restarts from zero
        void setVelocity(const volVectorField& Ut);

        //- Forget the velocity (it is the caller's)
        void clearVelocity();

        //- Time spent sampling since setVelocity [s]
        double seconds() const
        {
            return seconds_;
        }

        //- u~ at the points, inside = 0 where no cell holds the point (the
        //  library's call; an error needs setVelocity first)
        virtual void sample
        (
            rust::Slice<const double> x,
            rust::Slice<const double> y,
            rust::Slice<double> u,
            rust::Slice<double> v,
            rust::Slice<std::uint8_t> inside
        );
};


} // End namespace Foam

#endif

// ************************************************************************* //
