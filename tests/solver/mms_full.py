# Body force and mass source of the full-mode manufactured solution (tests/solver/solver_test.cc,
# FullSolver.ManufacturedSolutionConverges): strong form rho (u.grad)u - div(2 eta D) + grad p = f,
# div u = source, cylindrical axisymmetric components. Run: python3 mms_full.py
import sympy as sp
r,z=sp.symbols('r z', positive=True)
ur = sp.sin(r)*sp.cos(z)
ut = r*r*sp.sin(z)
uz = sp.cos(r)*sp.exp(z)/3
p  = sp.sin(r*z) - sp.sin(2)   # zero at (2,1): the pinned corner
eta = 1 + r*z
rho = 1
Drr=sp.diff(ur,r); Dtt=ur/r; Dzz=sp.diff(uz,z)
Drt=(sp.diff(ut,r)-ut/r)/2; Drz=(sp.diff(ur,z)+sp.diff(uz,r))/2; Dtz=sp.diff(ut,z)/2
T = lambda D: 2*eta*D
trr,ttt,tzz,trt,trz,ttz = [T(x) for x in (Drr,Dtt,Dzz,Drt,Drz,Dtz)]
divr = sp.diff(trr,r)+sp.diff(trz,z)+(trr-ttt)/r
divt = sp.diff(trt,r)+sp.diff(ttz,z)+2*trt/r
divz = sp.diff(trz,r)+sp.diff(tzz,z)+trz/r
convr = ur*sp.diff(ur,r)+uz*sp.diff(ur,z)-ut**2/r
convt = ur*sp.diff(ut,r)+uz*sp.diff(ut,z)+ur*ut/r
convz = ur*sp.diff(uz,r)+uz*sp.diff(uz,z)
fr = rho*convr - divr + sp.diff(p,r)
ft = rho*convt - divt
fz = rho*convz - divz + sp.diff(p,z)
src = sp.diff(ur,r)+ur/r+sp.diff(uz,z)
for name,e in (('f_r',fr),('f_t',ft),('f_z',fz),('source',src)):
    print(name, '=', sp.ccode(sp.simplify(e)).replace('r','R').replace('sqRt','sqrt').replace('expR','exp'), ';')
