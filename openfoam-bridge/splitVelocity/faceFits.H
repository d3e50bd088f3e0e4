/*---------------------------------------------------------------------------*\
Class
    Foam::faceFits

Description
    The two cell-centred fits of a face quantity that the split-velocity method uses,
    each a least-squares fit whose matrix depends on the (static) mesh only and is
    built and inverted at its first call:

    - cellForce: the vector whose components along the segments owner -> neighbour
      best fit a face force's line integrals (weights |S_f|/|d|^2; segments to the
      face centre on fixed-pressure patches, to the neighbour rank's cell centre on
      processor patches). The same as fvc::reconstruct on
      orthogonal cells off the boundary; walls, with no segment, do not count as a
      zero force; on sliver cells whose face normals are nearly parallel it stays
      bounded, where reconstruct does not.
    - reconstructFlux: fvc::reconstruct of a face flux (the vector whose normal
      components best fit flux/|S_f|), with the empty direction of a 2D mesh made
      invertible cell by cell. On a mesh of parallelograms (27 degrees)
      fvc::reconstruct of fvc::flux(U) came out wrong at every other cell
      (v = 8,600 m/s for U = 174 m/s; v1912's inv(tensorField) handles the empty
      direction by a test on the first cell only, the likely cause, not traced
      further), and the particles, moving with it, left the vortex in one step
      (tests/test_cell_force.py).

SourceFiles
    faceFits.C

\*---------------------------------------------------------------------------*/

#ifndef faceFits_H
#define faceFits_H

#include "fvCFD.H"

namespace Foam
{

class faceFits
{
    // Private data

        const fvMesh& mesh_;

        //- The pressure, whose fixed-value patches carry cellForce's boundary
        //  segments
        const volScalarField& p_;

        //- The inverse of cellForce's matrix sum_f |S_f| d d/|d|^2 per cell
        mutable autoPtr<symmTensorField> cellForceInverse_;

        //- The inverse of reconstructFlux's matrix sum_f S_f S_f/|S_f| per cell
        mutable autoPtr<symmTensorField> reconstructInverse_;


    // Private Member Functions

        //- The inverse of cellForce's least-squares matrix (built at the first
        //  call)
        const symmTensorField& cellForceInverse() const;

        //- Does cellForce fit the patch's faces (fixed-pressure and processor
        //  patches, as faceSegments), and along which segments
        bool hasSegments(const fvPatch& fp) const;
        tmp<vectorField> segments(const fvPatch& fp) const;


public:

    // Constructors

        //- The fits on p's mesh
        explicit faceFits(const volScalarField& p);


    // Member Functions

        //- The cell-centred force of a face force F_f = I_f |S_f|/(n.d) (I_f the
        //  line integral along the segment d) [the face force's dimensions per
        //  area], named vpmCellForce
        tmp<volVectorField> cellForce(const surfaceScalarField& faceForce) const;

        //- The cell-centred vector of a face flux, named reconstruct(flux)
        tmp<volVectorField> reconstructFlux(const surfaceScalarField& flux) const;
};


} // End namespace Foam

#endif

// ************************************************************************* //
