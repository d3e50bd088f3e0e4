/*---------------------------------------------------------------------------*\
    splitVelocity: Utilde's numerics default to U's. A stock case names its schemes,
    solvers and relaxation factors for U (div(phi,U), laplacian(nuEff,U), solvers U and
    UFinal...); the coupled solver's momentum equation is for Utilde, so without this
    every such entry would have to be written again by hand. Each entry the case gives
    for U is given to Utilde too, unless the case names Utilde itself (a literal key, or
    a pattern that matches Utilde and not U): an explicit Utilde entry overrides. What
    was taken is logged once, and again if the dictionaries are re-read during the run
    (runTimeModifiable), when it is taken again.

    Pattern keys of the schemes ("div(phi,(U|k))") are not rewritten (which names they
    stand for is not known): such a case gives Utilde's schemes itself, or OpenFOAM
    stops naming the missing one.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include <cctype>

// * * * * * * * * * * * * * * * Local Functions  * * * * * * * * * * * * * * //

namespace
{

// fvSchemes and solution (fvSolution) parse their dictionaries into private members
// only in their private read(const dictionary&), and their public read() re-reads the
// file, which would drop what was added here. An explicit instantiation may name a
// private member ([temp.explicit]: access checking does not apply to it): the usual
// idiom below takes the address of each read(const dictionary&) that way, and nothing
// else of the classes is touched.
template<class Tag, typename Tag::type Member>
struct grantAccess
{
    friend typename Tag::type get(Tag)
    {
        return Member;
    }
};

struct fvSchemesRead
{
    typedef void (Foam::fvSchemes::*type)(const Foam::dictionary&);
    friend type get(fvSchemesRead);
};
template struct grantAccess<fvSchemesRead, &Foam::fvSchemes::read>;

struct solutionRead
{
    typedef void (Foam::solution::*type)(const Foam::dictionary&);
    friend type get(solutionRead);
};
template struct grantAccess<solutionRead, &Foam::solution::read>;


bool nameChar(const char c)
{
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
}


// key with the word U replaced by Ut ("div(phi,U)" -> "div(phi,Utilde)"), or empty if
// U does not appear in it as a word (not in "Ux", "UMean", "Utilde")
std::string renamed(const std::string& key, const std::string& U, const std::string& Ut)
{
    std::string out;
    bool any = false;
    size_t i = 0;
    while (i < key.size())
    {
        const size_t j = key.find(U, i);
        if (j == std::string::npos)
        {
            out += key.substr(i);
            break;
        }
        const size_t e = j + U.size();
        const bool word =
            (j == 0 || !nameChar(key[j - 1])) && (e == key.size() || !nameChar(key[e]));
        out += key.substr(i, j - i);
        out += word ? Ut : U;
        any = any || word;
        i = e;
    }
    return any ? out : std::string();
}


// Give nameT the entry that name finds in d, unless the case names nameT itself. True
// if an entry was added.
bool inherit(Foam::dictionary& d, const Foam::word& name, const Foam::word& nameT)
{
    using namespace Foam;
    const dictionary::const_searcher fromU(d.csearch(name, keyType::REGEX));
    if (!fromU.found())
    {
        return false;
    }
    const dictionary::const_searcher own(d.csearch(nameT, keyType::REGEX));
    if (own.found())
    {
        const keyType& k = own.ptr()->keyword();
        if (!k.isPattern() || !k.match(name) || own.ptr() == fromU.ptr())
        {
            return false;
        }
    }
    const entry& e = *fromU.ptr();
    if (e.isDict())
    {
        d.add(keyType(nameT), e.dict());
    }
    else
    {
        d.add(new primitiveEntry(keyType(nameT), e.stream()));
    }
    return true;
}


// The schemes of every U-named literal key of sub-dictionary sub of d, for Ut
void inheritSchemes
(
    Foam::dictionary& d,
    const char* sub,
    const Foam::word& U,
    const Foam::word& Ut,
    Foam::DynamicList<Foam::string>& taken
)
{
    using namespace Foam;
    if (!d.isDict(sub))
    {
        return;
    }
    dictionary& s = d.subDict(sub);
    for (const entry& e : dictionary(s))
    {
        if (e.keyword().isPattern())
        {
            continue;
        }
        const std::string to(renamed(e.keyword(), U, Ut));
        if (!to.empty() && inherit(s, word(e.keyword()), word(to, false)))
        {
            taken.append(string(std::string(sub) + '/' + to));
        }
    }
}


// The entries of U and UFinal in sub-dictionary path of d (solvers,
// relaxationFactors/fields...), for Ut and UtFinal
void inheritFields
(
    Foam::dictionary& d,
    const Foam::wordList& path,
    const Foam::word& U,
    const Foam::word& Ut,
    Foam::DynamicList<Foam::string>& taken
)
{
    using namespace Foam;
    dictionary* s = &d;
    std::string where;
    for (const word& p : path)
    {
        if (!s->isDict(p))
        {
            return;
        }
        s = &s->subDict(p);
        where += (where.empty() ? "" : "/") + std::string(p);
    }
    for (const word& suffix : {word(""), word("Final")})
    {
        if (inherit(*s, U + suffix, Ut + suffix))
        {
            taken.append(string(where + '/' + Ut + suffix));
        }
    }
}

// The compressible energy source's viscous term (splitVelocityEnergy.C), which stock
// rhoPimpleFoam has no scheme for: as the momentum equation's viscous term if the case
// names one, else Gauss linear (what every stock tutorial uses there)
void inheritEnergyViscousScheme
(
    Foam::dictionary& d,
    const Foam::word& U,
    Foam::DynamicList<Foam::string>& taken
)
{
    using namespace Foam;
    if (!d.isDict("divSchemes"))
    {
        return;
    }
    dictionary& div = d.subDict("divSchemes");
    const word devRhoReff("div(devRhoReff)");
    const dictionary::const_searcher def(div.csearch("default"));
    const bool hasDefault =
        def.found() && !def.ptr()->isDict()
     && word(def.ptr()->stream()) != "none";
    if (div.found(devRhoReff) || hasDefault)
    {
        return;
    }
    const word viscous("div(((rho*nuEff)*dev2(T(grad(" + U + ")))))");
    const dictionary::const_searcher v(div.csearch(viscous));
    if (v.found() && !v.ptr()->isDict())
    {
        div.add(new primitiveEntry(keyType(devRhoReff), v.ptr()->stream()));
    }
    else
    {
        div.add
        (
            new primitiveEntry
            (
                keyType(devRhoReff),
                List<token>{token(word("Gauss")), token(word("linear"))}
            )
        );
    }
    taken.append(string("divSchemes/" + devRhoReff));
}

} // End anonymous namespace


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

bool Foam::splitVelocity::numericsInherited() const
{
    // Each entry taken is still in the dictionaries (a re-read drops them all): a few
    // literal lookups, every step, instead of inheritNumerics' copies
    for (const string& where : numericsTaken_)
    {
        const bool schemes = where.find("Schemes/") != string::npos;
        const dictionary* d = schemes ? &mesh_.schemesDict() : &mesh_.solutionDict();
        const std::string path(where);
        size_t i = 0;
        for (size_t j = path.find('/'); j != std::string::npos; j = path.find('/', i))
        {
            const word sub(path.substr(i, j - i));
            if (!d->isDict(sub, keyType::LITERAL))
            {
                return false;
            }
            d = &d->subDict(sub, keyType::LITERAL);
            i = j + 1;
        }
        if (!d->found(word(path.substr(i), false), keyType::LITERAL))
        {
            return false;
        }
    }
    return true;
}


void Foam::splitVelocity::inheritNumerics()
{
    if (numericsChecked_ && numericsInherited())
    {
        return;
    }
    numericsChecked_ = true;
    const word& U = U_.name();
    const word Ut("Utilde");
    fvMesh& mesh = const_cast<fvMesh&>(mesh_);

    DynamicList<string> taken;
    {
        dictionary& d = const_cast<dictionary&>(mesh.schemesDict());
        for
        (
            const char* sub
          : {
                "ddtSchemes", "d2dt2Schemes", "gradSchemes", "divSchemes",
                "laplacianSchemes", "interpolationSchemes", "snGradSchemes"
            }
        )
        {
            inheritSchemes(d, sub, U, Ut, taken);
        }
        if (rho_)
        {
            inheritEnergyViscousScheme(d, U, taken);
        }
        if (taken.size())
        {
            (static_cast<fvSchemes&>(mesh).*get(fvSchemesRead()))(d);
        }
    }
    const label nSchemes = taken.size();
    {
        dictionary& d = const_cast<dictionary&>(mesh.solutionDict());
        inheritFields(d, {"solvers"}, U, Ut, taken);
        if (d.isDict("relaxationFactors"))
        {
            const dictionary& r = d.subDict("relaxationFactors");
            if (r.found("fields") || r.found("equations"))
            {
                inheritFields(d, {"relaxationFactors", "fields"}, U, Ut, taken);
                inheritFields(d, {"relaxationFactors", "equations"}, U, Ut, taken);
            }
            else
            {
                inheritFields(d, {"relaxationFactors"}, U, Ut, taken);
            }
        }
        if (taken.size() > nSchemes)
        {
            (static_cast<solution&>(mesh).*get(solutionRead()))(d);
        }
    }
    numericsTaken_ = taken;
    if (taken.size())
    {
        Info<< "splitVelocity: " << Ut << " takes " << U << "'s numerics where the case"
            << " gives it none (an explicit " << Ut << " entry overrides): "
            << flatOutput(taken) << endl;
    }
}


// ************************************************************************* //
