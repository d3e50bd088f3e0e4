/*---------------------------------------------------------------------------*\
Class
    Foam::vpmDip

Description
    Face interpolation of rho, h or e that takes the vortex core's thermodynamic dip
    from the particles (rust_vpm::dip; docs/coupling.md, "The core's thermodynamic
    dip"), for vpmRhoPimpleFoam:

        interpolate(rho) vpmDip rho cubic;
        div(phi,h)       Gauss vpmDip h QUICK;

    The face value is scheme(phi - phi^) + phi^_f: the named scheme interpolates only
    the rest of the field, and the dip's own face value phi^_f comes from the particles.
    phi^_f is the one whose flux difference is the derivative of the dip at the cell
    centres, so the mesh transports the dip, a cell or two wide, at the stream's speed
    instead of the lagging phase speed of a discrete derivative.

    - h: h^ of the homentropic core, carried by the particles.
    - rho: rho^ = rho h^/c^2 (isentropic: d rho = dp/c^2, dh = dp/rho), c^2 = gamma/psi.
    - e: e^ = p h^/(rho c^2) (de = p d rho/rho^2).
    rho/c^2 and p/(rho c^2) are taken from the mesh (cell values, linear at faces), a
    second-order approximation of a dip a few per cent deep: whatever the dip misses
    stays in the rest, which the named scheme interpolates, and the field itself stays
    on the mesh, so the scheme is conservative whatever the particles carry.
    The particles' face value is exact where the face sits in a uniform orthogonal
    lattice along its normal (the sums of rust_vpm::dip::face_enthalpy_dip assume one):
    the face orthogonal, midway between the cell centres, and both cells as wide along
    the normal as the centres are apart. On every other internal face (stretched or
    skewed cells, as near an airfoil) the dip takes the named scheme too, so there the
    face value is the named scheme's on the rest plus on the dip. Boundary faces take
    the named scheme's value. Without particles carrying a dip (no coupling, seeded
    particles only) it is the named scheme, value for value.

    A compressible step interpolates rho a dozen times (pEqn, the hat mass flux, the
    face force, phi~), mostly with nothing changed in between, and each call costs two
    corrections of the named scheme: the weights and the correction are kept (by
    particleEnthalpyDip, as OpenFOAM makes a new scheme object at every call) and given
    again while the field, the thermodynamic fields the factor reads (psi and T; p too
    for e: their event numbers, OpenFOAM's count of each change), the flux of a
    flux-dependent scheme, the particles' dip and the time are those they were
    computed from.

SourceFiles
    vpmDip.C

\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "surfaceInterpolationScheme.H"
#include "fluidThermo.H"
#include "addToRunTimeSelectionTable.H"
#include "profiling.H"

namespace Foam
{

class vpmDip
:
    public surfaceInterpolationScheme<scalar>
{
    //- rho, h or e
    word field_;

    //- The scheme that interpolates the rest
    tmp<surfaceInterpolationScheme<scalar>> rest_;

    //- Its specification as given (e.g. "limitedLinear 1"), and the flux it was
    //  made with (null without): part of the name a kept value is kept under
    string restSpec_;
    const surfaceScalarField* faceFlux_ = nullptr;

    //- The tokens left in the scheme's specification, as text
    static string remaining(Istream& is)
    {
        string spec;
        if (ITstream* its = dynamic_cast<ITstream*>(&is))
        {
            for (label i = its->tokenIndex(); i < its->size(); ++i)
            {
                OStringStream os;
                os << (*its)[i];
                spec += " " + os.str();
            }
        }
        return spec;
    }

    void readField(Istream& is)
    {
        field_ = word(is);
        if (field_ != "rho" && field_ != "h" && field_ != "e")
        {
            FatalIOErrorInFunction(is)
                << "vpmDip: unknown field '" << field_ << "'; expected rho, h or e"
                << " followed by the scheme for the rest (e.g. vpmDip h QUICK)"
                << exit(FatalIOError);
        }
    }

    //- The particles' dip of the coupling on this mesh (in its object registry),
    //  if they carry one
    const particleEnthalpyDip* source() const
    {
        const splitVelocity* vpm = splitVelocity::findActive(mesh());
        return vpm && vpm->enthalpyDip().carried() ? &vpm->enthalpyDip() : nullptr;
    }

    //- The factor f with phi^ = f h^: 1, rho/c^2 or p/(rho c^2), at the cells
    tmp<volScalarField> factor(const volScalarField& vf) const
    {
        if (field_ == "h")
        {
            return tmp<volScalarField>
            (
                new volScalarField
                (
                    IOobject("vpmDipFactor", mesh().time().timeName(), mesh()),
                    mesh(),
                    dimensionedScalar("one", dimless, 1.0)
                )
            );
        }
        const fluidThermo& thermo =
            mesh().lookupObject<fluidThermo>(basicThermo::dictName);
        // psi/gamma = 1/c^2
        const volScalarField invC2(thermo.psi()/thermo.gamma());
        if (field_ == "rho")
        {
            return tmp<volScalarField>(new volScalarField("vpmDipFactor", vf*invC2));
        }
        return tmp<volScalarField>
        (
            new volScalarField("vpmDipFactor", thermo.p()*invC2/thermo.rho())
        );
    }

    //- What a kept value was computed from (class notes): the event numbers of
    //  the field, of the thermodynamic fields its factor reads and of the flux,
    //  the particles' dip and the time
    labelList from(const volScalarField& vf, const particleEnthalpyDip& hHat) const
    {
        labelList in(7, label(-1));
        in[0] = vf.eventNo();
        in[1] = hHat.revision();
        in[2] = mesh().time().timeIndex();
        const fluidThermo* thermo =
            mesh().findObject<fluidThermo>(basicThermo::dictName);
        if (thermo && field_ != "h")
        {
            in[3] = thermo->psi().eventNo();
            in[4] = thermo->T().eventNo();
            in[5] = field_ == "e" ? thermo->p().eventNo() : label(-1);
        }
        in[6] = faceFlux_ ? faceFlux_->eventNo() : label(-1);
        return in;
    }

    //- The name a value is kept under
    word keptName(const word& what, const volScalarField& vf) const
    {
        return
            "vpmDip::" + what + "(" + field_ + "," + vf.name() + "," + restSpec_
          + "," + (faceFlux_ ? faceFlux_->name() : word("none")) + ")";
    }

    //- The kept value if every rank has it: computing it exchanges processor-patch
    //  values, so a rank must not skip what another computes (the event numbers are
    //  each rank's own)
    static const surfaceScalarField* keptEverywhere
    (
        const particleEnthalpyDip& hHat,
        const word& name,
        const labelList& in
    )
    {
        const surfaceScalarField* kept = hHat.kept(name, in);
        bool everywhere = kept != nullptr;
        if (Pstream::parRun())
        {
            reduce(everywhere, andOp<bool>());
        }
        return everywhere ? kept : nullptr;
    }

    //- A copy of a kept value
    static tmp<surfaceScalarField> copy(const surfaceScalarField& kept)
    {
        return tmp<surfaceScalarField>(new surfaceScalarField(kept));
    }

public:

    TypeName("vpmDip");

    vpmDip(const fvMesh& mesh, Istream& is)
    :
        surfaceInterpolationScheme<scalar>(mesh)
    {
        readField(is);
        restSpec_ = remaining(is);
        rest_ = surfaceInterpolationScheme<scalar>::New(mesh, is);
    }

    vpmDip(const fvMesh& mesh, const surfaceScalarField& faceFlux, Istream& is)
    :
        surfaceInterpolationScheme<scalar>(mesh),
        faceFlux_(&faceFlux)
    {
        readField(is);
        restSpec_ = remaining(is);
        rest_ = surfaceInterpolationScheme<scalar>::New(mesh, faceFlux, is);
    }

    vpmDip(const vpmDip&) = delete;
    void operator=(const vpmDip&) = delete;

    //- The rest's weights
    tmp<surfaceScalarField> weights(const volScalarField& vf) const
    {
        const particleEnthalpyDip* hHat = source();
        if (!hHat)
        {
            return rest_().weights(vf);
        }
        const labelList in(from(vf, *hHat));
        const word name(keptName("weights", vf));
        if (const surfaceScalarField* w = keptEverywhere(*hHat, name, in))
        {
            return copy(*w);
        }
        tmp<surfaceScalarField> w
        (
            rest_().weights(volScalarField("rest", vf - factor(vf)*hHat->cells()))
        );
        hHat->keep(name, in, w());
        return w;
    }

    bool corrected() const
    {
        return source() || rest_().corrected();
    }

    //- scheme(rest) + dip_f - weights(dip), so that the interpolation with the
    //  weights plus this correction is scheme(rest) + dip_f
    tmp<surfaceScalarField> correction(const volScalarField& vf) const
    {
        const particleEnthalpyDip* hHat = source();
        if (!hHat)
        {
            return rest_().correction(vf);
        }
        const labelList in(from(vf, *hHat));
        const word name(keptName("correction", vf));
        if (const surfaceScalarField* c = keptEverywhere(*hHat, name, in))
        {
            return copy(*c);
        }
        tmp<surfaceScalarField> c(evaluateCorrection(vf, *hHat));
        hHat->keep(name, in, c());
        return c;
    }

    //- The correction, computed (the scheme notes)
    tmp<surfaceScalarField> evaluateCorrection
    (
        const volScalarField& vf,
        const particleEnthalpyDip& dipSource
    ) const
    {
        addProfiling(vpmDip, "vpmDip::evaluateCorrection." + field_);
        const particleEnthalpyDip* hHat = &dipSource;
        const tmp<volScalarField> f(factor(vf));
        const volScalarField dip("dip", f()*hHat->cells());
        const volScalarField rest("rest", vf - dip);
        const tmp<surfaceScalarField> w(rest_().weights(rest));
        tmp<surfaceScalarField> tcorr
        (
            new surfaceScalarField
            (
                "vpmDipCorrection",
                -surfaceInterpolationScheme<scalar>::interpolate(dip, w)
            )
        );
        surfaceScalarField& corr = tcorr.ref();
        const scalarField& hFace = hHat->faces();
        const surfaceScalarField fFace
        (
            surfaceInterpolationScheme<scalar>::interpolate(f(), mesh().weights())
        );
        // Off the uniform lattice the dip's face value is the named scheme's
        const boolList& uniform = hHat->latticeFaces();
        tmp<surfaceScalarField> dipCorr;
        if (rest_().corrected())
        {
            dipCorr = rest_().correction(dip);
        }
        // Said once per field: how much of the mesh takes the particles' face values
        static wordHashSet reported;
        if (!reported.found(field_))
        {
            reported.insert(field_);
            label nUniform = 0;
            forAll(uniform, facei)
            {
                nUniform += uniform[facei];
            }
            Info<< "vpmDip " << field_ << ": the particles' face values on "
                << returnReduce(nUniform, sumOp<label>()) << " of "
                << returnReduce(uniform.size(), sumOp<label>())
                << " internal faces (a uniform orthogonal lattice), "
                << rest_().type() << " on the rest" << endl;
        }
        scalarField& c = corr.primitiveFieldRef();
        forAll(c, facei)
        {
            if (uniform[facei])
            {
                c[facei] += fFace[facei]*hFace[facei];
            }
            else
            {
                c[facei] = dipCorr.valid() ? dipCorr()[facei] : 0;
            }
        }
        // Boundary faces: the rest's value plus the dip there, i.e. the field's own.
        // Processor faces are internal faces of the whole mesh: as those above
        const List<boolList>& patchUniform = hHat->patchLatticeFaces();
        const List<scalarField>& patchHFace = hHat->patchFaces();
        forAll(corr.boundaryField(), patchi)
        {
            fvsPatchScalarField& cp = corr.boundaryFieldRef()[patchi];
            if (!cp.coupled())
            {
                cp = Zero;
                continue;
            }
            const boolList& on = patchUniform[patchi];
            const scalarField fp(fFace.boundaryField()[patchi]);
            forAll(cp, i)
            {
                if (i < on.size() && on[i])
                {
                    cp[i] += fp[i]*patchHFace[patchi][i];
                }
                else
                {
                    cp[i] = dipCorr.valid() ? dipCorr().boundaryField()[patchi][i] : 0;
                }
            }
        }
        if (rest_().corrected())
        {
            corr += rest_().correction(rest);
        }
        return tcorr;
    }
};

defineTypeNameAndDebug(vpmDip, 0);
surfaceInterpolationScheme<scalar>::addMeshConstructorToTable<vpmDip>
    addvpmDipMeshConstructorToTable_;
surfaceInterpolationScheme<scalar>::addMeshFluxConstructorToTable<vpmDip>
    addvpmDipMeshFluxConstructorToTable_;

} // End namespace Foam
