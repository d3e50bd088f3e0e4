/*---------------------------------------------------------------------------*\
Function
    Foam::combineProcessorFaces

Description
    One value per processor face, seen from both sides: each rank evaluates a face
    quantity of the particles at its own faces (its FMM to the tolerance, not to the
    bit), and both sides of a processor face then take cop(mine, the neighbour's)
    (syncTools::syncBoundaryFaceList), a combination that gives the two sides the same
    value, or its negative for an oriented one, to the bit. Values of the other patches
    are left as they are; a serial run is not touched.

\*---------------------------------------------------------------------------*/

#ifndef processorFaces_H
#define processorFaces_H

#include "fvCFD.H"
#include "syncTools.H"

namespace Foam
{

//- patchValues[patchi]: the values of the mesh's patch patchi (any size on the
//  patches that are not coupled)
template<class Type, class CombineOp>
void combineProcessorFaces
(
    const fvMesh& mesh,
    List<Field<Type>>& patchValues,
    const CombineOp& cop
)
{
    if (!Pstream::parRun())
    {
        return;
    }
    const label nInternal = mesh.nInternalFaces();
    Field<Type> boundaryValues(mesh.nFaces() - nInternal, Zero);
    forAll(mesh.boundary(), patchi)
    {
        const fvPatch& fp = mesh.boundary()[patchi];
        if (fp.coupled())
        {
            SubList<Type>(boundaryValues, fp.size(), fp.start() - nInternal) =
                patchValues[patchi];
        }
    }
    syncTools::syncBoundaryFaceList(mesh, boundaryValues, cop);
    forAll(mesh.boundary(), patchi)
    {
        const fvPatch& fp = mesh.boundary()[patchi];
        if (fp.coupled())
        {
            patchValues[patchi] =
                SubList<Type>(boundaryValues, fp.size(), fp.start() - nInternal);
        }
    }
}

} // End namespace Foam

#endif

// ************************************************************************* //
