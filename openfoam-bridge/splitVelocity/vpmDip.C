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
    face force, phi~), and each call would cost two corrections of the named scheme,
    of the dip and of the rest. The factor f is therefore taken once per time step, at
    the step's first interpolation (after the particles have moved, from the fields
    the previous step ended with): phi^ = f h^, its face values and the named scheme's
    correction of it (a flux-dependent scheme's with the flux of that call) are then
    fixed for the step, and only the rest's correction follows the field, as stock
    pays. That changes what the dip takes by f's change over one step (rho and T by a
    fraction of a per cent), which the rest absorbs, and off the lattice the dip's
    upwind side where the flux changes sign within the step, where the flux is
    nearly zero; the face value stays one per face, so the scheme stays conservative. The weights and the correction are also
    kept (by particleEnthalpyDip, as OpenFOAM makes a new scheme object at every
    call) and given again while the field, the flux of a flux-dependent scheme, the
    particles' dip and the time are those they were computed from (their event
    numbers, OpenFOAM's count of each change).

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

    //- What a kept value was computed from (class notes): the event number of the
    //  field and of the flux, the particles' dip and the time
    labelList from(const volScalarField& vf, const particleEnthalpyDip& hHat) const
    {
        labelList in(4, label(-1));
        in[0] = vf.eventNo();
        in[1] = hHat.revision();
        in[2] = mesh().time().timeIndex();
        in[3] = faceFlux_ ? faceFlux_->eventNo() : label(-1);
        return in;
    }

    //- What the step's frozen dip was computed from: the particles' dip and the time
    labelList step(const particleEnthalpyDip& hHat) const
    {
        labelList in(2);
        in[0] = hHat.revision();
        in[1] = mesh().time().timeIndex();
        return in;
    }

    //- phi^ = f h^ at the cells, with the factor f of the step's first call (class
    //  notes); its face values f_f h^_f on the lattice faces are kept beside it
    const volScalarField& dipCells
    (
        const volScalarField& vf,
        const particleEnthalpyDip& hHat
    ) const
    {
        const labelList in(step(hHat));
        const word name(keptName("dip", vf));
        const volScalarField* kept = hHat.keptCells(name, in);
        bool everywhere = kept != nullptr;
        if (Pstream::parRun())
        {
            reduce(everywhere, andOp<bool>());
        }
        if (everywhere)
        {
            return *kept;
        }
        const tmp<volScalarField> f(factor(vf));
        hHat.keepCells(name, in, volScalarField("dip", f()*hHat.cells()));

        // The particles' face values, internal and processor faces (zero off the lattice)
        surfaceScalarField onFaces
        (
            "vpmDipFaces",
            surfaceInterpolationScheme<scalar>::interpolate(f(), mesh().weights())
        );
        onFaces.primitiveFieldRef() *= hHat.faces();
        const List<boolList>& patchUniform = hHat.patchLatticeFaces();
        const List<scalarField>& patchHFace = hHat.patchFaces();
        forAll(onFaces.boundaryField(), patchi)
        {
            fvsPatchScalarField& fp = onFaces.boundaryFieldRef()[patchi];
            const boolList& on = patchUniform[patchi];
            forAll(fp, i)
            {
                fp[i] = fp.coupled() && i < on.size() && on[i] ? fp[i]*patchHFace[patchi][i] : 0;
            }
        }
        hHat.keep(keptName("dipFaces", vf), in, onFaces);
        return *hHat.keptCells(name, in);
    }

    //- The named scheme's correction of the step's dip (a flux-dependent scheme: with
    //  the flux of the step's first call; class notes)
    const surfaceScalarField& dipCorrection
    (
        const volScalarField& vf,
        const particleEnthalpyDip& hHat,
        const volScalarField& dip
    ) const
    {
        const labelList in(step(hHat));
        const word name(keptName("dipCorrection", vf));
        if (const surfaceScalarField* c = keptEverywhere(hHat, name, in))
        {
            return *c;
        }
        hHat.keep(name, in, rest_().correction(dip)());
        return *hHat.kept(name, in);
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
            rest_().weights(volScalarField("rest", vf - dipCells(vf, *hHat)))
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
        const volScalarField& dip = dipCells(vf, *hHat);
        const surfaceScalarField* keptFaces = hHat->kept(keptName("dipFaces", vf), step(*hHat));
        if (!keptFaces)
        {
            FatalErrorInFunction
                << "vpmDip " << field_ << ": the dip's face values of this step are missing"
                << abort(FatalError);
        }
        const surfaceScalarField& dipFaces = *keptFaces;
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
        // Off the uniform lattice the dip's face value is the named scheme's
        const boolList& uniform = hHat->latticeFaces();
        const surfaceScalarField* dipCorr =
            rest_().corrected() ? &dipCorrection(vf, *hHat, dip) : nullptr;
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
                c[facei] += dipFaces[facei];
            }
            else
            {
                c[facei] = dipCorr ? (*dipCorr)[facei] : 0;
            }
        }
        // Boundary faces: the rest's value plus the dip there, i.e. the field's own.
        // Processor faces are internal faces of the whole mesh: as those above
        const List<boolList>& patchUniform = hHat->patchLatticeFaces();
        forAll(corr.boundaryField(), patchi)
        {
            fvsPatchScalarField& cp = corr.boundaryFieldRef()[patchi];
            if (!cp.coupled())
            {
                cp = Zero;
                continue;
            }
            const boolList& on = patchUniform[patchi];
            const scalarField& dp = dipFaces.boundaryField()[patchi];
            forAll(cp, i)
            {
                if (i < on.size() && on[i])
                {
                    cp[i] += dp[i];
                }
                else
                {
                    cp[i] = dipCorr ? dipCorr->boundaryField()[patchi][i] : 0;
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
