/*---------------------------------------------------------------------------*\
Class
    Foam::faceSegments

Description
    The segments along which the momentum source (Eq. 14) is integrated, one per
    face whose flux the pressure equation sets: owner -> neighbour of every internal
    face (a processor face is one: owner -> the neighbour rank's cell), owner -> face
    centre on fixed-pressure patches (elsewhere the velocity condition fixes the
    flux). Registered with the particle library as a segment set;
    a segment's line integral I becomes the face value I deltaCoeff |S_f|, what
    snGrad(p)|S_f| is for p, with the coefficients the pressure Laplacian uses.

SourceFiles
    faceSegments.C

\*---------------------------------------------------------------------------*/

#ifndef faceSegments_H
#define faceSegments_H

#include "fvCFD.H"
#include <vector>
#include "vpmLibrary.H"

namespace Foam
{

class faceSegments
{
    // Private data

        const fvMesh& mesh_;

        //- Each segment's patch (-1: internal) and face (in the patch)
        labelList patch_;
        labelList face_;

        //- The library's segment set
        size_t set_;


public:

    // Constructors

        //- The segments of p's mesh, registered with the library
        faceSegments(const volScalarField& p, vpm::Solver& solver);


    // Member Functions

        //- The library's segment set
        size_t set() const
        {
            return set_;
        }

        label size() const
        {
            return face_.size();
        }

        //- Ut (x and y) at the two ends of every segment
        void ends
        (
            const volVectorField& Ut,
            std::vector<double>& ua,
            std::vector<double>& va,
            std::vector<double>& ub,
            std::vector<double>& vb
        ) const;

        //- Line integrals along the segments -> face values x deltaCoeff x |S_f|
        //  (zero on the faces without a segment; parallel: one value per processor
        //  face, the two sides' evaluations antisymmetrised)
        void toFaces
        (
            const std::vector<double>& lineIntegral,
            surfaceScalarField& faceValue
        ) const;
};


} // End namespace Foam

#endif

// ************************************************************************* //
