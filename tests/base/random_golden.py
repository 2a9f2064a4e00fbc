# An independent Python implementation of std::mt19937_64 (checked against the standard's
# 10000th output) and of base/random.hpp's distributions; it printed the golden values of
# tests/base/random_test.cpp. Run: /usr/bin/python3 tests/base/random_golden.py
import math
M=(1<<64)-1
class MT64:
    def __init__(s, seed):
        s.mt=[0]*312; s.mt[0]=seed&M
        for i in range(1,312):
            s.mt[i]=(6364136223846793005*(s.mt[i-1]^(s.mt[i-1]>>62))+i)&M
        s.i=312
    def __call__(s):
        if s.i>=312:
            for k in range(312):
                y=(s.mt[k]&0xFFFFFFFF80000000)|(s.mt[(k+1)%312]&0x7FFFFFFF)
                v=s.mt[(k+156)%312]^(y>>1)
                if y&1: v^=0xB5026F5AA96619E9
                s.mt[k]=v
            s.i=0
        y=s.mt[s.i]; s.i+=1
        y^=(y>>29)&0x5555555555555555
        y^=(y<<17)&0x71D67FFFEDA60000
        y^=(y<<37)&0xFFF7EEE000000000
        y^=y>>43
        return y&M
def u01(r): return (r()>>11)*2.0**-53
def idx(r,n):
    t=((1<<64)-n)%n
    x=r()
    while x<t: x=r()
    return x%n
def n01(r):
    while True:
        u=2.0*u01(r)-1.0; v=2.0*u01(r)-1.0; s=u*u+v*v
        if not (s>=1.0 or s==0.0): break
    return u*math.sqrt(-2.0*math.log(s)/s)
r=MT64(5489)
for _ in range(9999): r()
print("10000th", r())
r=MT64(42); print("u01", [u01(r).hex() for _ in range(4)])
r=MT64(42); print("ureal", [(-8+16*u01(r)).hex() for _ in range(3)])
r=MT64(42); print("idx7", [idx(r,7) for _ in range(12)])
r=MT64(42); print("n01", [n01(r).hex() for _ in range(6)])
r=MT64(2026); import statistics
xs=[n01(r) for _ in range(200000)]; print(statistics.mean(xs), statistics.pstdev(xs))
