/*---------------------------------------------------------------------------*\
Class
    Foam::splitVelocityRegistryEntry

Description
    The active coupling's entry in its mesh's object registry, under the name
    splitVelocity::typeName: how the vpmDip interpolation scheme, which sees only the
    mesh, finds the coupling (splitVelocity::findActive). A holder rather than
    splitVelocity itself: as a regIOobject the class would take on IOobject's
    interface, and its write() (the particles at write times) would hide
    regIOobject::write. Never read or written.

SourceFiles
    splitVelocity.C

\*---------------------------------------------------------------------------*/

#ifndef splitVelocityRegistryEntry_H
#define splitVelocityRegistryEntry_H

#include "regIOobject.H"
#include "fvMesh.H"

namespace Foam
{

class splitVelocity;

class splitVelocityRegistryEntry
:
    public regIOobject
{
    const splitVelocity& coupling_;

public:

    TypeNameNoDebug("splitVelocityRegistryEntry");

    //- Register the coupling with its mesh
    splitVelocityRegistryEntry(const fvMesh& mesh, const splitVelocity& coupling);

    const splitVelocity& coupling() const
    {
        return coupling_;
    }

    //- Nothing to write: the entry is NO_WRITE
    virtual bool writeData(Ostream&) const
    {
        return true;
    }
};

} // End namespace Foam

#endif

// ************************************************************************* //
