/*---------------------------------------------------------------------------*\
    augurFoam: the Augur gas node as an OpenFOAM application.
    Copyright (C) 2026 the Augur authors.

    This program is free software: you can redistribute it and/or modify it
    under the terms of the GNU General Public License as published by the
    Free Software Foundation, either version 3 of the License, or (at your
    option) any later version. See the file COPYING in this folder.

    This program is distributed in the hope that it will be useful, but
    WITHOUT ANY WARRANTY; without even the implied warranty of
    MERCHANTABILITY or FITNESS FOR A PARTICULAR PURPOSE.

Description
    Set the superficial-velocity inlets for the current time (createInlets.H).
\*---------------------------------------------------------------------------*/

forAll(inletPatches, i)
{
    const label patchi = inletPatches[i];
    const scalarField& epsb = eps.boundaryField()[patchi];
    vectorField Ub(epsb.size(), inletValues[i].value(runTime.value()));
    Ub /= epsb;
    U.boundaryFieldRef()[patchi] == Ub;
}
