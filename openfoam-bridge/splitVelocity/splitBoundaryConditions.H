/*---------------------------------------------------------------------------*\
Class
    Foam::splitBoundaryConditions

Description
    How the boundary conditions of the total velocity u become those of u~ (u = u~ +
    u^; docs/coupling.md, "Boundary conditions"):

    - fixed values (the fixedValue family: noSlip, flowRateInletVelocity...) give
      u~_b = u_b - u^_b;
    - mixed and directionMixed conditions (inletOutlet, freestream,
      pressureInletOutletVelocity...) keep u's fraction and gradient at every step,
      with u~_ref = u_ref - u^_b;
    - zero-gradient stays zero-gradient in u~;
    - slip and symmetry patches keep u~'s own type, and the solver's flux there is
      set so that the total normal flux vanishes (slipPatches);
    - constraint patches (empty, cyclic...) keep theirs.

    Any other condition is refused, naming the patch.

SourceFiles
    splitBoundaryConditions.C

\*---------------------------------------------------------------------------*/

#ifndef splitBoundaryConditions_H
#define splitBoundaryConditions_H

#include "fvCFD.H"

namespace Foam
{

class splitBoundaryConditions
{
    // Private data

        //- The patch types of u~
        wordList UtildeTypes_;

        //- Patches whose velocity condition fixes the value
        labelList fixedValuePatches_;

        //- Patches whose velocity condition is mixed or directionMixed
        labelList mixedPatches_;
        labelList directionMixedPatches_;

        //- Patches whose velocity condition is a slip or symmetry one
        labelList slipPatches_;


    // Private Member Functions

        //- On a mixed or directionMixed patch: u~ takes u's fraction and
        //  gradient, with u~_ref = u_ref - u^_b
        template<class MixedPatch>
        static void followMixed
        (
            const label patchi,
            const volVectorField& U,
            const volVectorField& Uhat,
            volVectorField& Utilde
        );


public:

    // Constructors

        //- From the conditions of u (FatalError for unsupported ones)
        explicit splitBoundaryConditions(const volVectorField& U);


    // Member Functions

        //- The patch types of u~
        const wordList& UtildeTypes() const
        {
            return UtildeTypes_;
        }

        //- Patches whose velocity condition is a slip or symmetry one
        const labelList& slipPatches() const
        {
            return slipPatches_;
        }

        //- u~_b = u_b - u^_b on fixed-value patches; on mixed ones, u's fraction
        //  and gradient with u~_ref = u_ref - u^_b
        void constrain
        (
            const volVectorField& U,
            const volVectorField& Uhat,
            volVectorField& Utilde
        ) const;
};


} // End namespace Foam

#endif

// ************************************************************************* //
