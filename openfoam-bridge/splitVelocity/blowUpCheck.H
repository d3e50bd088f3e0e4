/*---------------------------------------------------------------------------*\
Class
    Foam::blowUpCheck

Description
    The coupled solvers' per-step check that the run has not blown up: a field that
    is not finite, or beyond a factor (100) times its scale at the start, stops the
    run with a message naming the field, the cell, where it is and the last good time
    written, before the step's fields are written. The scales: the largest |u| of the
    cells, of the boundary values (a lid, an inlet) and of the particles' u^, so that
    a case that starts from rest is not held to a zero scale; |p - p_mean| no less
    than the dynamic pressure 1/2 rho |u|^2 and, compressible, the acoustic rho c |u|
    of a flow started impulsively (c from the mean p and rho with gamma 1.4: a
    scale); the largest rho. Compressible solvers also check the energy (checkEnergy).

SourceFiles
    blowUpCheck.C

\*---------------------------------------------------------------------------*/

#ifndef blowUpCheck_H
#define blowUpCheck_H

#include "fvCFD.H"

namespace Foam
{

class blowUpCheck
{
    // Private data

        const fvMesh& mesh_;

        //- A field beyond this factor times its scale stops the run
        scalar factor_;

        //- The scales at the start: |u| [m/s], p_mean and |p - p_mean| [Pa or
        //  m2/s2], rho [kg/m3] (1 incompressible)
        scalar UScale_;
        scalar pRef_;
        scalar pScale_;
        scalar rhoScale_;

        //- The last time written, for the message
        word lastWrite_;


    // Private Member Functions

        //- The last good time written, for the messages
        word lastGoodTime() const;

        //- Stop with a message naming the cell if a magnitude is not finite or
        //  beyond the bound
        void checkField
        (
            const word& name,
            const scalarField& magnitude,
            const scalar bound
        ) const;


public:

    // Constructors

        //- Unit scales on the mesh, until setScales
        explicit blowUpCheck(const fvMesh& mesh);


    // Member Functions

        //- The scales from the start (rho null when incompressible)
        void setScales
        (
            const volVectorField& U,
            const volVectorField& Uhat,
            const volScalarField& p,
            const volScalarField* rho
        );

        //- A time was written completely
        void written(const word& timeName)
        {
            lastWrite_ = timeName;
        }

        //- Check U, Utilde, p (and rho)
        void check
        (
            const volVectorField& U,
            const volVectorField& Utilde,
            const volScalarField& p,
            const volScalarField* rho
        ) const;

        //- Stop, naming the cell, where he is not finite or below its value at
        //  T = 1 K (before the thermo turns it into a negative temperature without
        //  saying where)
        void checkEnergy
        (
            const volScalarField& he,
            const volScalarField& heAtOneKelvin
        ) const;
};


} // End namespace Foam

#endif

// ************************************************************************* //
