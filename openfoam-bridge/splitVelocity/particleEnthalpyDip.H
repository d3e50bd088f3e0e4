/*---------------------------------------------------------------------------*\
Class
    Foam::particleEnthalpyDip

Description
    The particles' enthalpy dip h^ [J/kg] (rust_vpm::dip; docs/coupling.md, "The
    core's thermodynamic dip"), for the vpmDip interpolation scheme: at the cell
    centres and boundary faces, and its face values at the internal faces, those
    whose flux difference is the derivative of h^ at the cell centres, where point
    values of h^ would lag. Evaluated once per particle move (clear).

    The face values' sums hold only on a uniform orthogonal lattice along the face
    normal, to 1%: the face orthogonal, midway between the cell centres, and both
    cells as wide along the normal as the centres are apart (latticeFaces); the face
    values are zero on the other faces.

    It also keeps what vpmDip made of the dip (kept, keep): OpenFOAM makes a new
    scheme object at every interpolation, so the scheme cannot keep it itself.

SourceFiles
    particleEnthalpyDip.C

\*---------------------------------------------------------------------------*/

#ifndef particleEnthalpyDip_H
#define particleEnthalpyDip_H

#include "fvCFD.H"
#include "vpmLibrary.H"
#include <map>
#include <string>

namespace Foam
{

class particleEnthalpyDip
{
    // Private data

        const fvMesh& mesh_;

        //- The particles
        const vpm::Solver& solver_;

        //- h^ at the cells and boundary faces, and at the internal faces, until
        //  the particles next move
        mutable autoPtr<volScalarField> cellDip_;
        mutable autoPtr<scalarField> faceDip_;

        //- The same on processor patches (faces of the whole mesh whose neighbour
        //  cell is another rank's; empty on the other patches)
        mutable autoPtr<List<scalarField>> patchFaceDip_;

        //- The lattice faces, internal and on processor patches (the mesh is
        //  static: once per run)
        mutable autoPtr<boolList> lattice_;
        mutable autoPtr<List<boolList>> patchLattice_;

        //- Counts the clear()s: what vpmDip keys its kept values on
        label revision_ = 0;

        //- vpmDip's weights and corrections, by name, with what each came from
        struct keptValue
        {
            labelList from;
            autoPtr<surfaceScalarField> value;
        };
        mutable std::map<std::string, keptValue> kept_;

        //- vpmDip's cell fields (the dip it froze for the step), likewise
        struct keptCellValue
        {
            labelList from;
            autoPtr<volScalarField> value;
        };
        mutable std::map<std::string, keptCellValue> keptCells_;


    // Private Member Functions

        //- Is a face with these cells in a uniform orthogonal lattice?
        static bool onLattice
        (
            const vector& Sf,
            const point& Cf,
            const point& Cown,
            const point& Cnei,
            const scalar Vown,
            const scalar Vnei
        );

        void buildLattice() const;
        void evaluateFaces() const;


public:

    // Constructors

        particleEnthalpyDip(const fvMesh& mesh, const vpm::Solver& solver);


    // Member Functions

        //- Do the particles carry the core's enthalpy dip?
        bool carried() const;

        //- h^ at the cell centres (and the boundary faces; on processor patches
        //  the neighbour's cells, OpenFOAM's convention) [J/kg]
        const volScalarField& cells() const;

        //- h^'s face values at the internal faces (zero off the lattice) [J/kg]
        const scalarField& faces() const;

        //- The internal faces where the face values' sums hold
        const boolList& latticeFaces() const;

        //- The same for the processor patches' faces, per patch
        const List<scalarField>& patchFaces() const;
        const List<boolList>& patchLatticeFaces() const;

        //- The particles moved: evaluate again at the next call
        void clear();

        //- Changes at every clear()
        label revision() const
        {
            return revision_;
        }

        //- The value kept under this name if it came from these inputs, else null
        const surfaceScalarField* kept(const word& name, const labelList& from) const;

        //- Keep a value under this name, with the inputs it came from
        void keep
        (
            const word& name,
            const labelList& from,
            const surfaceScalarField& value
        ) const;

        //- The same for cell fields
        const volScalarField* keptCells(const word& name, const labelList& from) const;
        void keepCells
        (
            const word& name,
            const labelList& from,
            const volScalarField& value
        ) const;
};


} // End namespace Foam

#endif

// ************************************************************************* //
