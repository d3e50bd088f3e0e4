/*---------------------------------------------------------------------------*\
    faceFluxPoints: where u^ is evaluated on each face. See faceFluxPoints.H.
\*---------------------------------------------------------------------------*/

#include "faceFluxPoints.H"
#include "particleEnthalpyDip.H"

namespace
{
// 3-point Gauss-Legendre on [0, 1]: exact for polynomials of degree 5 along the edge
const double gaussNodes[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
const double gaussWeights[3] = {5.0/18.0, 8.0/18.0, 5.0/18.0};
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::faceFluxPoints::appendCentre
(
    const label facei,
    DynamicList<point>& points
) const
{
    points.append(mesh_.faceCentres()[facei]);
}


void Foam::faceFluxPoints::appendGauss(const label facei, DynamicList<point>& points)
{
    // The face's edge in the x-y plane: its two points farthest apart in x-y (a side
    // face of a one-cell-thick mesh spans z between the same two x-y points)
    const face& f = mesh_.faces()[facei];
    const pointField& P = mesh_.points();
    label a = f[0], b = f[0];
    scalar best = -1;
    forAll(f, i)
    {
        for (label j = i + 1; j < f.size(); ++j)
        {
            const vector d = P[f[i]] - P[f[j]];
            const scalar l = sqr(d.x()) + sqr(d.y());
            if (l > best)
            {
                best = l;
                a = f[i];
                b = f[j];
            }
        }
    }
    const scalar z = mesh_.faceCentres()[facei].z();
    for (int k = 0; k < 3; ++k)
    {
        point q = P[a] + gaussNodes[k]*(P[b] - P[a]);
        q.z() = z;
        points.append(q);
    }
    ++nGauss_;
}


bool Foam::faceFluxPoints::onHalfLattice
(
    const vector& n,
    const vector& d,
    const scalar magSf,
    const scalar V
)
{
    static const scalar tol = 0.01;
    const scalar h = mag(d & n);
    return mag(d) - h < tol*h && mag(V/magSf - 2*h) < tol*2*h;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::faceFluxPoints::faceFluxPoints
(
    const fvMesh& mesh,
    const particleEnthalpyDip& lattice
)
:
    mesh_(mesh)
{
    const boolList& internal = lattice.latticeFaces();
    const List<boolList>& processor = lattice.patchLatticeFaces();
    // (DynamicLists: a List appended to point by point would be copied at every point)
    DynamicList<label> first(mesh_.nFaces() + 1);
    DynamicList<point> points(3*mesh_.nFaces());
    for (label facei = 0; facei < mesh_.nInternalFaces(); ++facei)
    {
        first.append(points.size());
        internal[facei] ? appendCentre(facei, points) : appendGauss(facei, points);
    }
    forAll(mesh_.boundary(), patchi)
    {
        const fvPatch& fp = mesh_.boundary()[patchi];
        const boolList& on = processor[patchi];
        const vectorField n(fp.nf());
        const vectorField d(fp.Cf() - fp.Cn());
        forAll(fp, i)
        {
            first.append(points.size());
            const bool midpoint =
                fp.coupled()
              ? (i < on.size() && on[i])
              : onHalfLattice(n[i], d[i], fp.magSf()[i], mesh_.V()[fp.faceCells()[i]]);
            midpoint
              ? appendCentre(fp.start() + i, points)
              : appendGauss(fp.start() + i, points);
        }
    }
    first.append(points.size());
    first_.transfer(first);
    points_.transfer(points);

    // Both sides of a processor face take the same rule (the lattice test is the
    // same face seen from either side); said once for the whole mesh
    Info<< "splitVelocity: the particles' face flux by 3-point Gauss on "
        << returnReduce(nGauss_, sumOp<label>()) << " of "
        << returnReduce(size(), sumOp<label>())
        << " faces (off a uniform orthogonal lattice), the face centre on the rest"
        << endl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::faceFluxPoints::average
(
    std::vector<double>& u,
    std::vector<double>& v,
    const label offset
) const
{
    // In place, face by face: face j's mean goes to offset + j, at or before its first
    // point, after every earlier face's points have been read
    for (label j = 0; j < size(); ++j)
    {
        const label q = offset + first_[j];
        if (first_[j + 1] - first_[j] == 3)
        {
            u[offset + j] =
                gaussWeights[0]*u[q] + gaussWeights[1]*u[q + 1] + gaussWeights[2]*u[q + 2];
            v[offset + j] =
                gaussWeights[0]*v[q] + gaussWeights[1]*v[q + 1] + gaussWeights[2]*v[q + 2];
        }
        else
        {
            u[offset + j] = u[q];
            v[offset + j] = v[q];
        }
    }
}


// ************************************************************************* //
