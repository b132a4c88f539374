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
    Reading the coupling fields eps, Us, Ksl, S of augurFoam from a time
    folder. A field file that is absent gives the no-particle default
    (eps = 1, Us = 0, Ksl = 0, S = 0) with zeroGradient on every patch.
\*---------------------------------------------------------------------------*/

#ifndef augurCouplingFields_H
#define augurCouplingFields_H

#include "fvCFD.H"
#include "zeroGradientFvPatchFields.H"

namespace augur
{

using namespace Foam;

//- Read field `name` from time folder `instance` if its file is there, else
//  a uniform `deflt` with zeroGradient patches. Not registered: the caller
//  copies the values into its persistent field.
template<class Type>
tmp<GeometricField<Type, fvPatchField, volMesh>> readCouplingField
(
    const fvMesh& mesh,
    const word& instance,
    const word& name,
    const dimensionSet& dims,
    const Type& deflt
)
{
    typedef GeometricField<Type, fvPatchField, volMesh> fieldType;
    IOobject io(name, instance, mesh, IOobject::MUST_READ, IOobject::NO_WRITE, false);
    if (io.typeHeaderOk<fieldType>(true))
    {
        tmp<fieldType> tf(new fieldType(io, mesh));
        if (tf().dimensions() != dims)
        {
            FatalErrorInFunction
                << "field " << name << " in " << instance << " has dimensions "
                << tf().dimensions() << ", expected " << dims << exit(FatalError);
        }
        return tf;
    }
    io.readOpt() = IOobject::NO_READ;
    return tmp<fieldType>
    (
        new fieldType
        (
            io, mesh, dimensioned<Type>(name, dims, deflt),
            zeroGradientFvPatchField<Type>::typeName
        )
    );
}

//- The persistent (registered) coupling field, initialised from the start time folder.
template<class Type>
GeometricField<Type, fvPatchField, volMesh> couplingField
(
    const fvMesh& mesh,
    const word& name,
    const dimensionSet& dims,
    const Type& deflt
)
{
    typedef GeometricField<Type, fvPatchField, volMesh> fieldType;
    tmp<fieldType> tf =
        readCouplingField<Type>(mesh, mesh.time().timeName(), name, dims, deflt);
    return fieldType
    (
        IOobject(name, mesh.time().timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        tf()
    );
}

//- Copy cell and patch values of `src` into `dst` (which stores its old
//  time first, if it keeps one). Patch values are copied as read (forced
//  assignment), so a fixedValue patch in the file takes effect too.
template<class Type>
void assignCouplingField
(
    GeometricField<Type, fvPatchField, volMesh>& dst,
    const GeometricField<Type, fvPatchField, volMesh>& src
)
{
    dst.primitiveFieldRef() = src.primitiveField();
    auto& bf = dst.boundaryFieldRef();
    forAll(bf, patchi)
    {
        bf[patchi] == src.boundaryField()[patchi];
    }
}

} // namespace augur

#endif
