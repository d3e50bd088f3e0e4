/*---------------------------------------------------------------------------*\
    particleSampler: u~ at the particles for the library's advance. See
    particleSampler.H.
\*---------------------------------------------------------------------------*/

#include "particleSampler.H"
#include "cellPointWeight.H"
#include "polyMeshTetDecomposition.H"
#include "volPointInterpolation.H"
#include "treeDataCell.H"
#include "indexedOctree.H"
#include "clockTime.H"
#include <stdexcept>

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

bool Foam::particleSampler::holds
(
    const tetIndices& tetIs,
    const point& pt,
    const label celli,
    barycentric& w
) const
{
    const scalar det = tetIs.tet(mesh_).pointToBarycentric(pt, w);
    const scalar tol = cellPointWeight::tol;
    return
        mag(det/mesh_.cellVolumes()[celli]) > tol
     && w[0] + tol > 0 && w[1] + tol > 0 && w[2] + tol > 0
     && w[0] + w[1] + w[2] < 1 + tol;
}


Foam::label Foam::particleSampler::findTet
(
    const point& pt,
    const label celli,
    barycentric& w
) const
{
    const List<tetIndices>& tets = cellTets_[celli];
    forAll(tets, teti)
    {
        if (holds(tets[teti], pt, celli, w))
        {
            return teti;
        }
    }
    scalar nearest = VGREAT;
    label best = 0;
    forAll(tets, teti)
    {
        const scalar d = tets[teti].tet(mesh_).nearestPoint(pt).distance();
        if (d < nearest)
        {
            nearest = d;
            best = teti;
        }
    }
    w = tets[best].tet(mesh_).pointToBarycentric(pt);
    return best;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::particleSampler::particleSampler(const fvMesh& mesh)
:
    mesh_(mesh),
    search_(mesh, polyMesh::FACE_PLANES),
    cellTets_(mesh.nCells()),
    z_(average(mesh.C().primitiveField()).z()),
    bounds_(mesh.points(), false),
    Ut_(nullptr),
    seconds_(0)
{
    // What the sampling builds on first use, and in parallel by collective calls, is
    // built here, on every rank: a rank whose cells hold no particle would never join
    // them (the tetrahedra's base points are synchronised across processor faces)
    mesh_.tetBasePtIs();
    search_.cellTree();
    forAll(cellTets_, celli)
    {
        cellTets_[celli] = polyMeshTetDecomposition::cellTetIndices(mesh_, celli);
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::particleSampler::setVelocity(const volVectorField& Ut)
{
    Ut_ = &Ut;
    Utp_.reset(volPointInterpolation::New(mesh_).interpolate(Ut).ptr());
    seconds_ = 0;
}


void Foam::particleSampler::clearVelocity()
{
    Ut_ = nullptr;
    Utp_.clear();
}


void Foam::particleSampler::sample
(
    rust::Slice<const double> x,
    rust::Slice<const double> y,
    rust::Slice<double> u,
    rust::Slice<double> v,
    rust::Slice<std::uint8_t> inside
)
{
    if (!Ut_)
    {
        // Reaches the library as an error of its advance
        throw std::logic_error("particleSampler: sampled before setVelocity");
    }
    clockTime clock;
    // A different count: other particles (seeded, removed, remeshed), no memory
    if (cell_.size() != x.size())
    {
        cell_.assign(x.size(), -1);
        tet_.assign(x.size(), -1);
    }
    const volVectorField& Ut = *Ut_;
    const pointVectorField& Utp = Utp_();
    label seed = -1;
    barycentric w;
    for (size_t k = 0; k < x.size(); ++k)
    {
        const point pt(x[k], y[k], z_);
        label celli = cell_[k];
        label teti = tet_[k];
        if (celli < 0 || !holds(cellTets_[celli][teti], pt, celli, w))
        {
            // A walk from the particle's own last cell, else from the previous
            // particle's (lattice order: a neighbour); the octree answers the first
            // point and points outside the mesh
            const label from = celli >= 0 ? celli : seed;
            celli = from < 0 ? -1 : search_.findCell(pt, from, false);
            if (celli < 0 && bounds_.contains(pt))
            {
                celli = search_.findCell(pt, -1, true);
            }
            if (celli < 0)
            {
                cell_[k] = tet_[k] = -1;
                u[k] = v[k] = 0;
                inside[k] = 0;
                continue;
            }
            teti = findTet(pt, celli, w);
        }
        seed = cell_[k] = celli;
        tet_[k] = teti;
        // interpolationCellPoint::interpolate(cellPointWeight), term by term
        const triFace fv(cellTets_[celli][teti].faceTriIs(mesh_));
        vector Uk = Ut[celli]*w[0];
        Uk += Utp[fv[0]]*w[1];
        Uk += Utp[fv[1]]*w[2];
        Uk += Utp[fv[2]]*w[3];
        u[k] = Uk.x();
        v[k] = Uk.y();
        inside[k] = 1;
    }
    if (Pstream::parRun())
    {
        combineRanks(u, v, inside);
    }
    seconds_ += clock.elapsedTime();
}


void Foam::particleSampler::combineRanks
(
    rust::Slice<double> u,
    rust::Slice<double> v,
    rust::Slice<std::uint8_t> inside
)
{
    const label n = label(u.size());
    const label none = Pstream::nProcs();
    labelList owner(n);
    for (label k = 0; k < n; ++k)
    {
        owner[k] = inside[k] ? Pstream::myProcNo() : none;
    }
    Pstream::listCombineGather(owner, minEqOp<label>());
    Pstream::listCombineScatter(owner);

    // One rank's value and zeros elsewhere: the sum is that value to the bit
    scalarList uv(2*n, Zero);
    for (label k = 0; k < n; ++k)
    {
        if (owner[k] == Pstream::myProcNo())
        {
            uv[2*k] = u[k];
            uv[2*k + 1] = v[k];
        }
    }
    Pstream::listCombineGather(uv, plusEqOp<scalar>());
    Pstream::listCombineScatter(uv);
    for (label k = 0; k < n; ++k)
    {
        u[k] = uv[2*k];
        v[k] = uv[2*k + 1];
        inside[k] = owner[k] < none;
    }
}


// ************************************************************************* //
