/*---------------------------------------------------------------------------*\
    splitVelocity: inline access and the library call. See splitVelocity.H.
\*---------------------------------------------------------------------------*/

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

inline vpm::Solver& Foam::splitVelocity::solver()
{
    return *vpm_();
}


inline const vpm::Solver& Foam::splitVelocity::solver() const
{
    return *vpm_();
}


template<class Call>
auto Foam::splitVelocity::call(const char* what, const Call& f) const
    -> decltype(f())
{
    return vpmLibrary::call(mesh_.time(), what, f);
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

inline bool Foam::splitVelocity::active() const
{
    return vpm_.valid();
}


inline bool Foam::splitVelocity::restarted() const
{
    return restarted_;
}


inline bool Foam::splitVelocity::energySourceOn() const
{
    return active() && energySource_;
}


inline Foam::volVectorField& Foam::splitVelocity::Utilde()
{
    return *UtildePtr_;
}


inline Foam::surfaceScalarField& Foam::splitVelocity::phiTilde()
{
    return *phiTildePtr_;
}


inline const Foam::volVectorField& Foam::splitVelocity::Uhat() const
{
    return *UhatPtr_;
}


inline const Foam::surfaceScalarField& Foam::splitVelocity::phiHat() const
{
    return *phiHatPtr_;
}


inline const Foam::surfaceScalarField& Foam::splitVelocity::faceForce() const
{
    return *faceForcePtr_;
}


inline const Foam::particleEnthalpyDip& Foam::splitVelocity::enthalpyDip() const
{
    return *dip_;
}


// ************************************************************************* //
