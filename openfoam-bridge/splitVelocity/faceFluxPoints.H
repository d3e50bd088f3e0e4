/*---------------------------------------------------------------------------*\
Class
    Foam::faceFluxPoints

Description
    Where u^ is evaluated on each face, for the particles' face flux
    phi^_f = mean(u^ . S_f) and the boundary values of u^: the face centre on faces
    of a uniform orthogonal lattice, three Gauss-Legendre points along the face's
    edge (in the x-y plane; the mesh is one cell thick) on every other face.

    phi^ must be divergence-free face by face: the pressure equation puts
    -div(phi^) into phi~, and what it cannot take as a gradient stays in u~ as
    vorticity. The face centre's value is the midpoint rule for the flux, off by
    (L/r_c)^2/24 of it across a core of radius r_c. On a uniform orthogonal lattice
    opposite faces err alike and the errors cancel in each cell's sum (0.8% rms of a
    core cell's flux on the convected vortex's h = 0.1 grid, the vorticity of u~
    0.04% of the peak after three steps of a vortex at rest); on a triangle mesh of
    the same size they do not (2.7%, and 2.4% of the peak in u~ after one step; the
    convected vortex's L2 0.06 at t = 1, 0.088 at t = 5). Three Gauss points leave
    1.4e-4 of the flux on the triangles (docs/coupling.md, "Faces off a uniform
    lattice"; docs/notes/2026-12-25-triangle-mesh-flux.md).

    Lattice faces, internal and processor: particleEnthalpyDip::latticeFaces (the
    face orthogonal, midway between the centres, both cells as wide along the normal
    as the centres are apart). A boundary face: orthogonal to the segment from its
    cell's centre, whose cell is twice as wide along the normal as that segment.

SourceFiles
    faceFluxPoints.C

\*---------------------------------------------------------------------------*/

#ifndef faceFluxPoints_H
#define faceFluxPoints_H

#include "fvCFD.H"
#include <vector>

namespace Foam
{

class particleEnthalpyDip;

class faceFluxPoints
{
    // Private data

        const fvMesh& mesh_;

        //- Per face (internal, then each patch's faces in order): the index of its
        //  first point among the faces' points, and (last entry) their count
        labelList first_;

        //- The points, face by face
        pointField points_;

        //- Faces with three points
        label nGauss_ = 0;


    // Private Member Functions

        void appendCentre(label facei, DynamicList<point>& points) const;
        void appendGauss(label facei, DynamicList<point>& points);

        //- A boundary face's half of the lattice test: unit normal n, d from the
        //  cell centre to the face centre, the cell's volume V
        static bool onHalfLattice
        (
            const vector& n,
            const vector& d,
            scalar magSf,
            scalar V
        );


public:

    // Constructors

        faceFluxPoints(const fvMesh& mesh, const particleEnthalpyDip& lattice);


    // Member Functions

        //- The points, for the library's point set
        const pointField& points() const
        {
            return points_;
        }

        //- Faces (internal and boundary, empty patches excluded)
        label size() const
        {
            return first_.size() - 1;
        }

        //- Faces with three points
        label nGauss() const
        {
            return nGauss_;
        }

        //- Each face's mean of values given at the points (offset: where the
        //  points start in u and v); in place: face j's mean goes to offset + j
        void average(std::vector<double>& u, std::vector<double>& v, label offset) const;
};


} // End namespace Foam

#endif

// ************************************************************************* //
