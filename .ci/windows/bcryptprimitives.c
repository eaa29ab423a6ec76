/*
 * A stand-in for bcryptprimitives.dll, for running relief.exe under Wine 8 only.
 *
 * Rust's standard library (1.78 and later) gets its random bytes from ProcessPrng, which
 * it imports from bcryptprimitives.dll. Windows 10 and later have that DLL; Wine 8 (Debian
 * 12's wine64) does not, so relief.exe fails to load before main. This DLL exports the one
 * function and forwards it to RtlGenRandom (SystemFunction036 in advapi32), which Wine has.
 * .ci/windows-wine.sh builds it with `x86_64-w64-mingw32-gcc -shared` and puts it
 * beside relief.exe, where the loader finds it first. Never ship it to real Windows.
 */
#include <windows.h>

/* RtlGenRandom; declared here rather than through ntsecapi.h's macro. */
BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

/* Same contract as Windows' ProcessPrng: fill cbData bytes, always return TRUE. */
__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE pbData, SIZE_T cbData)
{
    /* RtlGenRandom takes a ULONG length; SIZE_T is 64-bit, so go in chunks. */
    while (cbData > 0) {
        ULONG chunk = cbData > 0x40000000 ? 0x40000000 : (ULONG)cbData;
        if (!SystemFunction036(pbData, chunk)) {
            /* ProcessPrng cannot fail; a caller has no way to handle it. */
            ExitProcess(0xC0000001UL); /* STATUS_UNSUCCESSFUL */
        }
        pbData += chunk;
        cbData -= chunk;
    }
    return TRUE;
}
