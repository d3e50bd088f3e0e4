/*---------------------------------------------------------------------------*\
Namespace
    Foam::vpmLibrary

Description
    How the OpenFOAM side talks to the particle library (vpm::Solver, the interface
    that cxx generates from openfoam-bridge/src/bridge.rs): a call whose rust::Error
    becomes a FatalError saying what was asked for, and the slices of doubles the
    library reads and writes.

SourceFiles
    vpmLibrary.C

\*---------------------------------------------------------------------------*/

#ifndef vpmLibrary_H
#define vpmLibrary_H

#include "fvCFD.H"
#include <vector>
#include "vpm_bridge/src/bridge.rs.h"

namespace Foam
{
namespace vpmLibrary
{

//- Stop the run with a library error: what was asked for, the library's message
//  and the time
[[noreturn]] void fatal(const Time& runTime, const char* what, const rust::Error& err);

//- The result of a library call, f(); the library's error (a rust::Error naming
//  the call and the cause) stops the run with a FatalError (fatal)
template<class Call>
auto call(const Time& runTime, const char* what, const Call& f) -> decltype(f())
{
    try
    {
        return f();
    }
    catch (const rust::Error& err)
    {
        fatal(runTime, what, err);
    }
}

//- A read-only or writable view of doubles, for the library
inline rust::Slice<const double> input(const std::vector<double>& v)
{
    return rust::Slice<const double>(v.data(), v.size());
}

inline rust::Slice<const double> input(const UList<scalar>& v)
{
    return rust::Slice<const double>(v.cdata(), size_t(v.size()));
}

inline rust::Slice<double> output(std::vector<double>& v)
{
    return rust::Slice<double>(v.data(), v.size());
}

inline rust::Slice<double> output(UList<scalar>& v)
{
    return rust::Slice<double>(v.data(), size_t(v.size()));
}

//- x, y of a list of points (the particles live in the x-y plane, Eqs. 4-6)
void xy(const UList<point>& pts, std::vector<double>& x, std::vector<double>& y);

} // End namespace vpmLibrary
} // End namespace Foam

#endif

// ************************************************************************* //
