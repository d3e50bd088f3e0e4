/*---------------------------------------------------------------------------*\
    vpmLibrary: the library's errors as FatalErrors, and points as x, y lists.
    See vpmLibrary.H.
\*---------------------------------------------------------------------------*/

#include "vpmLibrary.H"
#include <cstdlib>

// * * * * * * * * * * * * * * * * Functions * * * * * * * * * * * * * * * * //

void Foam::vpmLibrary::fatal
(
    const Time& runTime,
    const char* what,
    const rust::Error& err
)
{
    FatalErrorInFunction
        << "vortex particle library, " << what << ": " << err.what()
        << nl << "    (time " << runTime.timeName() << ")"
        << exit(FatalError);

    // exit(FatalError) ends the run, or throws with FatalError.throwExceptions():
    // it does not return, which the compiler cannot see
    std::abort();
}


void Foam::vpmLibrary::xy
(
    const UList<point>& pts,
    std::vector<double>& x,
    std::vector<double>& y
)
{
    x.resize(pts.size());
    y.resize(pts.size());
    forAll(pts, i)
    {
        x[i] = pts[i].x();
        y[i] = pts[i].y();
    }
}


// ************************************************************************* //
