/*---------------------------------------------------------------------------*\
    splitVelocity: the particle field on the mesh. The library's point and segment
    sets, the particles' advance with u~ sampled at each particle (the sampler, a
    vpm::MeshSampler that the library calls), and u^, phi^ (and the face sources'
    particle part) evaluated from them.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "cellPointWeight.H"
#include "polyMeshTetDecomposition.H"
#include "volPointInterpolation.H"
#include <vector>

// * * * * * * * * * * * * * * * Local helpers * * * * * * * * * * * * * * * //

namespace
{

//- The particle sampler, which the library calls during the advance: u~ interpolated
//  from the cell centres and the mesh points (volPointInterpolation), continuous across
//  the faces, at the particles in the mid-plane z of the 2D mesh. It computes what
//  interpolationCellPoint::interpolate(pt, celli) does (cellPointWeight: the first of the
//  cell's tetrahedra that holds the point, else the nearest; the barycentric mix of the
//  cell value and the tetrahedron's three point values), with the tetrahedra of every
//  cell decomposed once rather than at each call, and tries first the tetrahedron that
//  held the same particle at the previous sample: a particle moves a fraction of a cell
//  per RK stage. (The per-call decomposition and search were a third of the sampling,
//  and the sampling half of the library's time on the BVI.)
class meshSampler
:
    public vpm::MeshSampler
{
    const Foam::fvMesh& mesh_;
    const Foam::meshSearch& search_;
    const Foam::volVectorField& Ut_;
    const Foam::pointVectorField Utp_;
    const Foam::List<Foam::List<Foam::tetIndices>>& cellTets_;
    std::vector<Foam::label>& cell_;
    std::vector<Foam::label>& tet_;
    const Foam::scalar z_;

    //- The weights of the point in tetrahedron tetIs of cell celli, if it holds it
    bool holds
    (
        const Foam::tetIndices& tetIs,
        const Foam::point& pt,
        const Foam::label celli,
        Foam::barycentric& w
    ) const
    {
        using Foam::cellPointWeight;
        const Foam::scalar det = tetIs.tet(mesh_).pointToBarycentric(pt, w);
        const Foam::scalar tol = cellPointWeight::tol;
        return
            Foam::mag(det/mesh_.cellVolumes()[celli]) > tol
         && w[0] + tol > 0 && w[1] + tol > 0 && w[2] + tol > 0
         && w[0] + w[1] + w[2] < 1 + tol;
    }

    //- cellPointWeight::findTetrahedron with the cached decomposition
    Foam::label findTet(const Foam::point& pt, const Foam::label celli, Foam::barycentric& w) const
    {
        const Foam::List<Foam::tetIndices>& tets = cellTets_[celli];
        forAll(tets, teti)
        {
            if (holds(tets[teti], pt, celli, w))
            {
                return teti;
            }
        }
        Foam::scalar nearest = Foam::VGREAT;
        Foam::label best = 0;
        forAll(tets, teti)
        {
            const Foam::scalar d = tets[teti].tet(mesh_).nearestPoint(pt).distance();
            if (d < nearest)
            {
                nearest = d;
                best = teti;
            }
        }
        w = tets[best].tet(mesh_).pointToBarycentric(pt);
        return best;
    }

public:

    //- Time spent sampling [s]
    double seconds = 0;

    meshSampler
    (
        const Foam::meshSearch& search,
        const Foam::volVectorField& Ut,
        const Foam::List<Foam::List<Foam::tetIndices>>& cellTets,
        std::vector<Foam::label>& cell,
        std::vector<Foam::label>& tet,
        const Foam::scalar z
    )
    :
        mesh_(Ut.mesh()),
        search_(search),
        Ut_(Ut),
        Utp_(Foam::volPointInterpolation::New(Ut.mesh()).interpolate(Ut)),
        cellTets_(cellTets),
        cell_(cell),
        tet_(tet),
        z_(z)
    {}

    //- u~ at the points, inside = 0 where no cell holds the point
    virtual void sample
    (
        rust::Slice<const double> x,
        rust::Slice<const double> y,
        rust::Slice<double> u,
        rust::Slice<double> v,
        rust::Slice<std::uint8_t> inside
    )
    {
        Foam::clockTime clock;
        // A different count: other particles (seeded, removed, remeshed), no memory
        if (cell_.size() != x.size())
        {
            cell_.assign(x.size(), -1);
            tet_.assign(x.size(), -1);
        }
        Foam::label seed = -1;
        Foam::barycentric w;
        for (size_t k = 0; k < x.size(); ++k)
        {
            const Foam::point pt(x[k], y[k], z_);
            Foam::label celli = cell_[k];
            Foam::label teti = tet_[k];
            if (celli < 0 || !holds(cellTets_[celli][teti], pt, celli, w))
            {
                // A walk from the particle's own last cell, else from the previous
                // particle's (lattice order: a neighbour); the octree answers the
                // first point and points outside the mesh
                const Foam::label from = celli >= 0 ? celli : seed;
                celli = from < 0 ? -1 : search_.findCell(pt, from, false);
                if (celli < 0)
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
            const Foam::triFace fv(cellTets_[celli][teti].faceTriIs(mesh_));
            Foam::vector Ut = Ut_[celli]*w[0];
            Ut += Utp_[fv[0]]*w[1];
            Ut += Utp_[fv[1]]*w[2];
            Ut += Utp_[fv[2]]*w[3];
            u[k] = Ut.x();
            v[k] = Ut.y();
            inside[k] = 1;
        }
        seconds += clock.elapsedTime();
    }
};

} // End anonymous namespace


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::splitVelocity::createPointSets()
{
    std::vector<double> x, y;

    // Cell centres, then face centres: internal, then each patch in order (one set, so
    // one FMM tree)
    pointField centres(mesh_.C().primitiveField());
    centres.append(mesh_.Cf().primitiveField());
    forAll(mesh_.boundary(), patchi)
    {
        centres.append(mesh_.Cf().boundaryField()[patchi]);
    }
    xy(centres, x, y);
    centreSet_ = call
    (
        "cell and face centres",
        [&]{ return solver().point_set_create(input(x), input(y), false); }
    );

    // Compressible: cell centres again, with grad u^ for the energy source's u~.s_m(u^)
    // (and cellForce's debug check)
    if (cellAcceleration_)
    {
        xy(mesh_.C().primitiveField(), x, y);
        cellSet_ = call
        (
            "cell centres with the gradient",
            [&]{ return solver().point_set_create(input(x), input(y), true); }
        );
    }
}


void Foam::splitVelocity::createSegmentSet()
{
    // Segments owner -> neighbour of internal faces, and owner -> face centre on
    // fixed-pressure patches (elsewhere the velocity condition fixes the flux)
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    const volVectorField& C = mesh_.C();
    DynamicList<point> a, b;
    DynamicList<label> segPatch, segFace;
    forAll(nei, facei)
    {
        a.append(C[own[facei]]);
        b.append(C[nei[facei]]);
        segPatch.append(-1);
        segFace.append(facei);
    }
    forAll(mesh_.boundary(), patchi)
    {
        const fvPatch& fp = mesh_.boundary()[patchi];
        if (fp.coupled())
        {
            FatalErrorInFunction
                << "patch " << fp.name() << ": coupled patches (cyclic, processor)"
                << " are not supported by the split-velocity method yet"
                << exit(FatalError);
        }
        if (!p_.boundaryField()[patchi].fixesValue())
        {
            continue;
        }
        const labelUList& fc = fp.faceCells();
        forAll(fc, i)
        {
            a.append(C[fc[i]]);
            b.append(fp.Cf()[i]);
            segPatch.append(patchi);
            segFace.append(i);
        }
    }
    segmentPatch_.transfer(segPatch);
    segmentFace_.transfer(segFace);
    std::vector<double> x, y, bx, by;
    xy(a, x, y);
    xy(b, bx, by);
    segmentSet_ = call
    (
        "face segments",
        [&]
        {
            return solver().segment_set_create
            (
                input(x), input(y), input(bx), input(by)
            );
        }
    );
}


void Foam::splitVelocity::evaluate(scalar t, bool withSource)
{
    volVectorField& Uhat = *UhatPtr_;
    surfaceScalarField& phiHat = *phiHatPtr_;

    clockTime clock;

    // u^ at cell centres, then at face centres (phi^ and the boundary values of u^)
    call("cell and face centres", [&]{ solver().point_set_update(centreSet_, t); });
    label nPoints = mesh_.nCells() + mesh_.nInternalFaces();
    forAll(mesh_.boundary(), patchi)
    {
        // Empty patches have no face values
        nPoints += mesh_.Cf().boundaryField()[patchi].size();
    }
    std::vector<double> u(nPoints), v(nPoints);
    call("u^", [&]{ solver().point_set_velocity(centreSet_, output(u), output(v)); });
    phaseTime_[1] = clock.timeIncrement();
    forAll(Uhat, celli)
    {
        Uhat[celli] = vector(u[celli], v[celli], 0);
    }

    const surfaceVectorField& Sf = mesh_.Sf();
    label k = mesh_.nCells();
    forAll(phiHat, facei)
    {
        phiHat[facei] = u[k]*Sf[facei].x() + v[k]*Sf[facei].y();
        ++k;
    }
    forAll(mesh_.boundary(), patchi)
    {
        fvsPatchScalarField& phip = phiHat.boundaryFieldRef()[patchi];
        fvPatchVectorField& Up = Uhat.boundaryFieldRef()[patchi];
        const vectorField& Sp = Sf.boundaryField()[patchi];
        vectorField values(Sp.size());
        forAll(Sp, i)
        {
            values[i] = vector(u[k], v[k], 0);
            ++k;
        }
        phip = values & Sp;
        Up == values;
    }

    if (!withSource)
    {
        return;
    }

    // The particle field along every face segment (and, compressible, at cell centres
    // with its gradient); the source then takes u~ from t^n
    clock.timeIncrement();
    call("face segments", [&]{ solver().segment_set_update(segmentSet_, t); });
    if (cellAcceleration_)
    {
        call
        (
            "cell centres with the gradient",
            [&]{ solver().point_set_update(cellSet_, t); }
        );
    }
    faceSources();
    phaseTime_[2] = clock.timeIncrement();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::splitVelocity::correct()
{
    if (!active())
    {
        return;
    }
    // (a re-read fvSchemes or fvSolution has lost Utilde's entries taken from U's)
    inheritNumerics();
    clockTime clock;
    const Time& runTime = mesh_.time();
    const scalar dt = runTime.deltaTValue();
    const scalar t0 = runTime.value() - dt;

    // Particles move with u^_p + u~^n (Eq. 7)
    {
        // Compressible: the particles take u~ from the mass flux that carries the mesh's
        // density, reconstruct(phi~/rho_f), not the cell-centred u~. On a core one or two
        // cells wide the two differ by a radial pattern (the cell-centred u~ converged at
        // 1% of the core's rotation rate), which shrank the particle core by 10% over 50
        // core radii (docs/coupling.md, "Which u~ moves the particles")
        tmp<volVectorField> tUtParticles(*UtildePtr_);
        if (rho_)
        {
            tUtParticles = tmp<volVectorField>
            (
                new volVectorField("UtildeParticles", *UtildePtr_)
            );
            tUtParticles.ref().primitiveFieldRef() = reconstructFlux
            (
                *phiTildePtr_/fvc::interpolate(*rho_)
            )().primitiveField();
        }
        // Interpolated through the mesh points, not reconstructed linearly in each cell
        // (cell value plus gradient): that jumps at every face, and a core a cell or two
        // wide samples the jumps as a spurious strain. Continuous interpolation took the
        // L2 after 50 core radii from 0.062 to 0.049 (compressible vortex), 0.021 to
        // 0.014 (convected vortex) and the BVI lift error from 0.0235 to 0.0211
        // (docs/coupling.md, "Time levels")
        if (cellTets_.size() != mesh_.nCells())
        {
            cellTets_.setSize(mesh_.nCells());
            forAll(cellTets_, celli)
            {
                cellTets_[celli] = polyMeshTetDecomposition::cellTetIndices(mesh_, celli);
            }
        }
        meshSampler sampler
        (
            search_(),
            tUtParticles(),
            cellTets_,
            particleCell_,
            particleTet_,
            average(mesh_.C().primitiveField()).z()
        );
        call("advance", [&]{ solver().advance(t0, dt, sampler); });
        phaseTime_[3] = sampler.seconds;
    }
    phaseTime_[0] = clock.elapsedTime();
    cellDipPtr_.clear();
    faceDipPtr_.clear();

    // u^, phi^ and the source at t^(n+1), with u~ of t^n in the source
    evaluate(runTime.value(), true);

    // The total velocity's boundary values at t^(n+1)
    U_.correctBoundaryConditions();
    constrainUtilde();

    stepLibraryTime_ = clock.elapsedTime();
    totalLibraryTime_ += stepLibraryTime_;
}


// ************************************************************************* //
