/* Stand-in for Windows' bcryptprimitives.dll under Wine 8.0, which lacks it: Rust's std (1.78+) takes
 * its random seed from bcryptprimitives!ProcessPrng, present on every Windows 10 and later. Forwards to
 * bcrypt!BCryptGenRandom (system-preferred RNG), which Wine has. Used only by tests/python/test_win64.py,
 * placed next to the test master in a throwaway WINEPREFIX; never shipped. */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG chunk = len > 0x7fffffff ? 0x7fffffff : (ULONG)len;
        if (BCryptGenRandom(NULL, data, chunk, BCRYPT_USE_SYSTEM_PREFERRED_RNG) != 0) return FALSE;
        data += chunk;
        len -= chunk;
    }
    return TRUE;
}
