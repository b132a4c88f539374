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
    Superficial-velocity inlets of augurFoam. constant/augurProperties may
    hold
        superficialInlets { <patch> <Function1 of time, vector>; ... }
    e.g. `zmin constant (0 0 0.2);` or `zmin table ((0 (0 0 0)) (1 (0 0 1)));`,
    and `faceCoefficient interpolateRAU | interpolateA;` (pEqn.H; default
    interpolateRAU, icoFoam's).
    U on such a patch must be `fixedValue`; every step its value is set to
    U_sup(t)/eps_b, with eps_b the voidage on the patch (zero-gradient: the
    adjacent cell's), so that the mass flux eps_b U_b . S_f is the
    superficial flux whatever the voidage next to the inlet. This is the
    built-in gas node's inlet (boundary-face voidage = adjacent cell's).
\*---------------------------------------------------------------------------*/

labelList inletPatches;
PtrList<Function1<vector>> inletValues;
// Face coefficient of the pressure equation (pEqn.H): false = icoFoam's.
bool interpolateA = false;
{
    IOdictionary augurProperties
    (
        IOobject
        (
            "augurProperties",
            runTime.constant(),
            mesh,
            IOobject::READ_IF_PRESENT,
            IOobject::NO_WRITE
        )
    );
    const word faceCoeff
    (
        augurProperties.getOrDefault<word>("faceCoefficient", "interpolateRAU")
    );
    if (faceCoeff != "interpolateRAU" && faceCoeff != "interpolateA")
    {
        FatalIOErrorInFunction(augurProperties)
            << "faceCoefficient " << faceCoeff
            << ": expected interpolateRAU (icoFoam's) or interpolateA"
            << exit(FatalIOError);
    }
    interpolateA = (faceCoeff == "interpolateA");
    Info<< "Face coefficient of the pressure equation: " << faceCoeff << nl << endl;
    if (augurProperties.found("superficialInlets"))
    {
        const dictionary& inlets = augurProperties.subDict("superficialInlets");
        const wordList names(inlets.toc());
        inletPatches.setSize(names.size());
        inletValues.setSize(names.size());
        forAll(names, i)
        {
            const label patchi = mesh.boundaryMesh().findPatchID(names[i]);
            if (patchi < 0)
            {
                FatalErrorInFunction
                    << "superficialInlets: no patch " << names[i] << exit(FatalError);
            }
            if (U.boundaryField()[patchi].type() != "fixedValue")
            {
                FatalErrorInFunction
                    << "superficialInlets: U on patch " << names[i] << " is "
                    << U.boundaryField()[patchi].type() << ", must be fixedValue"
                    << exit(FatalError);
            }
            inletPatches[i] = patchi;
            inletValues.set(i, Function1<vector>::New(names[i], inlets));
        }
    }
}
