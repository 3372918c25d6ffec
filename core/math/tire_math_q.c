/* SPDX-License-Identifier: MIT */
/*
 * tire_math_q.c - elementary functions in integer fixed point (tire_fixed.h,
 * docs/fixed-point.md). Tables hold exact values rounded to their Q format;
 * every product is one of the 16 x 16 -> 32-bit forms of tire_fixed.h.
 */
#include "math/tire_math_q.h"

#define Q_LOG2E_MINUS1_Q32 1901360723U /* (log2(e) - 1) 2^32 */
#define Q_EXP_NEG_ZERO_T 0x16000000U     /* t = 22 in Q24: e^-22 2^30 = 0.3 rounds to 0 */
#define Q_TWO_OVER_PI_Q32 2734261102U /* (2 / pi) 2^32 */
#define Q_TWO_PI_Q23 52707179U     /* (2 pi) 2^23: a table step's remainder to radians */
#define Q_SIXTH_Q18 43691U         /* 2^18 / 6, rounded */
/* 1 / (K_16 sqrt 2): K_16 = prod_{i<16} sqrt(1 + 2^-2i) = 1.64676025786545 is
 * the CORDIC gain after 16 rotations, sqrt 2 the length of the vector acos
 * rotates; in Q32. */
#define Q_CORDIC_INV_GAIN_Q32 1844227468U
#define Q_CORDIC_STEPS 16U
/* acos takes its series below 1 - x = 2^-3 (t < 0.505 rad: sinkage up to
 * R / 8), CORDIC beyond */
#define Q_ACOS_SERIES_MAX 0x8000000U
#define Q_SQRT2_Q31 3037000500U  /* sqrt(2) 2^31 */

/* d fr 2^-16 rounded down, exactly, for d < 2^23 and fr < 2^16, from two
 * 32-bit products: d fr = (d (fr >> 8)) 2^8 + d (fr & 255). */
static uint32_t interp16(uint32_t d, uint32_t fr)
{
    const uint32_t high = d * (fr >> 8U);
    const uint32_t low = (d * (fr & 0xFFU)) >> 8U;
    return (high + low) >> 8U;
}

uint32_t tire_leading_zeros_q(uint32_t x)
{
    uint32_t v = x;
    uint32_t n = 0U;
    if (v == 0U) {
        n = 32U;
    } else {
        if (v < 0x10000U) {
            v <<= 16U;
            n += 16U;
        }
        if (v < 0x1000000U) {
            v <<= 8U;
            n += 8U;
        }
        if (v < 0x10000000U) {
            v <<= 4U;
            n += 4U;
        }
        if (v < 0x40000000U) {
            v <<= 2U;
            n += 2U;
        }
        if (v < 0x80000000U) {
            n += 1U;
        }
    }
    return n;
}

int32_t tire_gain_apply_q(int32_t x, tire_gain_q_t g, bool *sat)
{
    uint32_t p = tire_umulhi_q(tire_abs_q(x), g.mant);
    if (p == 0U) {
        /* zero stays zero */
    } else if (g.shift >= 0) {
        const uint32_t s = (uint32_t)g.shift;
        if ((s >= 31U) || (p > (0x7FFFFFFFU >> s))) {
            p = 0x7FFFFFFFU;
            *sat = true;
        } else {
            p <<= s;
        }
    } else {
        const uint32_t s = (uint32_t)(-g.shift);
        p = ((s >= 32U) ? 0U : (p >> s));
    }
    return tire_signed_q(p, x < 0, sat);
}

/* One 16-bit digit of tire_udiv_q: floor((top 2^16 + next) / v) for a
 * normalised v (v >= 2^31, v = v1 2^16 + v0) and top < v, so the digit is
 * below 2^16. The estimate from v's high half is at most 2 too large
 * (Knuth's Algorithm D); *rem gets the remainder. */
static uint32_t udiv_digit(uint32_t top, uint32_t next, uint32_t v, uint32_t *rem)
{
    const uint32_t v1 = v >> 16U;
    const uint32_t v0 = v & 0xFFFFU;
    uint32_t q = top / v1;
    uint32_t r = top - (q * v1);
    while ((r <= 0xFFFFU) && ((q > 0xFFFFU) || ((q * v0) > ((r << 16U) | next)))) {
        q--;
        r += v1;
    }
    *rem = ((top << 16U) | next) - (q * v); /* the true remainder, < v: exact modulo 2^32 */
    return q;
}

uint32_t tire_udiv_q(uint64_t num, uint32_t den)
{
    /* Two 16-bit quotient digits by 32-bit divisions (the hardware UDIV of
     * Cortex-M3/M4, the library's on ARMv6-M) after shifting den up to
     * bit 31; a quotient below 2^32 means the high word is below den. */
    const uint32_t hi = (uint32_t)(num >> 32U);
    const uint32_t lo = (uint32_t)num;
    uint32_t q = 0U;
    if (hi == 0U) {
        q = lo / den;
    } else {
        const uint32_t s = tire_leading_zeros_q(den); /* < 32: den > 0 */
        const uint32_t v = den << s;
        const uint32_t top = (s == 0U) ? hi : ((hi << s) | (lo >> (32U - s)));
        const uint32_t low = lo << s;
        uint32_t rem = 0U;
        const uint32_t q1 = udiv_digit(top, low >> 16U, v, &rem);
        const uint32_t q0 = udiv_digit(rem, low & 0xFFFFU, v, &rem);
        q = (q1 << 16U) | q0;
    }
    return q;
}

int32_t tire_div_q(int32_t num, int32_t den, uint32_t frac, bool *sat)
{
    const uint32_t n = tire_abs_q(num);
    const uint32_t d = tire_abs_q(den);
    const bool negative = (num < 0) != (den < 0);
    uint32_t m = 0x7FFFFFFFU;
    const uint32_t f = (frac > 32U) ? 32U : frac;
    const uint64_t scaled = (uint64_t)n << f; /* n <= 2^31: below 2^64 */
    if ((d == 0U) && (n == 0U)) {
        m = 0U;
        *sat = true;
    } else if ((d == 0U) || ((scaled >> 31U) >= d)) {
        *sat = true; /* the quotient is at least 2^31 */
    } else {
        /* + d/2 rounds to nearest; the rounded quotient is at most 2^31 - 1 + 1 */
        const uint32_t half = d >> 1U;
        const uint32_t q = tire_udiv_q(scaled + (uint64_t)half, d);
        if (q > 0x7FFFFFFFU) {
            *sat = true;
        } else {
            m = q;
        }
    }
    return tire_signed_q(m, negative, sat);
}

int32_t tire_shift64_q(int64_t v, uint32_t s, bool *sat)
{
    const bool negative = v < 0;
    const uint64_t m = negative ? (0U - (uint64_t)v) : (uint64_t)v;
    uint64_t half = 0U;
    if (s > 0U) {
        const uint32_t below = s - 1U;
        half = (uint64_t)1U << below;
    }
    const uint64_t r = (m + half) >> s;
    const uint32_t low = (uint32_t)r;
    return tire_signed_q((r > 0xFFFFFFFFU) ? 0xFFFFFFFFU : low, negative, sat);
}

int32_t tire_mul_q(int32_t a, int32_t b, uint32_t s, bool *sat)
{
    const uint32_t x = tire_abs_q(a);
    const uint32_t y = tire_abs_q(b);
    const uint32_t xh = x >> 16U;
    const uint32_t xl = x & 0xFFFFU;
    const uint32_t yh = y >> 16U;
    const uint32_t yl = y & 0xFFFFU;
    const uint32_t ll = xl * yl;
    const uint32_t lh = xl * yh;
    const uint32_t hl = xh * yl;
    const uint32_t mid = (ll >> 16U) + (lh & 0xFFFFU) + (hl & 0xFFFFU); /* < 3 2^16 */
    const uint32_t lo = (mid << 16U) | (ll & 0xFFFFU);
    uint32_t hi = (xh * yh) + (lh >> 16U) + (hl >> 16U) + (mid >> 16U); /* x, y <= 2^31: below 2^31 */
    const uint32_t rounded = lo + ((uint32_t)1U << (s - 1U));
    hi += (rounded < lo) ? 1U : 0U;
    uint32_t m = (hi << (32U - s)) | (rounded >> s);
    if ((hi >> s) != 0U) {
        m = 0xFFFFFFFFU; /* tire_signed_q saturates it */
    }
    return tire_signed_q(m, (a < 0) != (b < 0), sat);
}

tire_pf_q_t tire_pf_make_q(uint64_t v, int32_t e)
{
    tire_pf_q_t r = {0U, 0};
    if (v != 0U) {
        uint64_t x = v;
        int32_t ex = e;
        while (x > 0xFFFFFFFFU) {
            x >>= 1U;
            ex++;
        }
        while (x < 0x80000000U) {
            x <<= 1U;
            ex--;
        }
        r.m = (uint32_t)x;
        r.e = ex;
    }
    return r;
}

tire_pf_q_t tire_pf_mul_q(tire_pf_q_t a, tire_pf_q_t b)
{
    return tire_pf_make_q(tire_umulhi_round_q(a.m, b.m), (a.e + b.e) + 32);
}

/* (a.m 2^31) / b.m is below 2^32. */
tire_pf_q_t tire_pf_div_q(tire_pf_q_t a, tire_pf_q_t b)
{
    return tire_pf_make_q(tire_udiv_q((uint64_t)a.m << 31U, b.m), (a.e - b.e) - 31);
}

tire_gain_q_t tire_pf_gain_q(tire_pf_q_t p, int32_t in_frac, int32_t out_frac)
{
    const tire_gain_q_t g = {p.m, ((32 + p.e) + out_frac) - in_frac};
    return g;
}

/* s (1 - s) / 2 in Q16 for s = fr 2^-16, fr < 2^16: the weight of the
 * second difference in quadratic (Newton forward) interpolation. */
static uint32_t second_weight(uint32_t fr)
{
    return (fr * (0x10000U - fr)) >> 17U;
}

/* 2^(-i/256) in Q30, i = 0..257: linear interpolation is within 9.2e-7
 * relative, quadratic within 1.4e-9. */
static const uint32_t exp2_q30[258] = {
    1073741824U, 1070838486U, 1067942999U, 1065055341U, 1062175491U, 1059303428U, 1056439131U, 1053582579U,
    1050733751U, 1047892626U, 1045059183U, 1042233401U, 1039415261U, 1036604740U, 1033801819U, 1031006477U,
    1028218693U, 1025438448U, 1022665720U, 1019900489U, 1017142735U, 1014392438U, 1011649578U, 1008914134U,
    1006186087U, 1003465416U, 1000752102U, 998046124U, 995347464U, 992656100U, 989972014U, 987295185U,
    984625594U, 981963222U, 979308048U, 976660054U, 974019220U, 971385527U, 968758955U, 966139485U,
    963527098U, 960921775U, 958323496U, 955732243U, 953147997U, 950570738U, 948000448U, 945437108U,
    942880699U, 940331203U, 937788600U, 935252872U, 932724001U, 930201967U, 927686753U, 925178340U,
    922676710U, 920181844U, 917693724U, 915212331U, 912737649U, 910269657U, 907808339U, 905353676U,
    902905651U, 900464244U, 898029440U, 895601218U, 893179563U, 890764456U, 888355878U, 885953814U,
    883558244U, 881169153U, 878786521U, 876410331U, 874040567U, 871677210U, 869320244U, 866969651U,
    864625413U, 862287515U, 859955938U, 857630665U, 855311680U, 852998965U, 850692504U, 848392279U,
    846098274U, 843810471U, 841528855U, 839253408U, 836984114U, 834720956U, 832463917U, 830212982U,
    827968132U, 825729353U, 823496627U, 821269938U, 819049271U, 816834607U, 814625932U, 812423229U,
    810226483U, 808035676U, 805850792U, 803671817U, 801498734U, 799331526U, 797170178U, 795014675U,
    792865000U, 790721137U, 788583072U, 786450787U, 784324269U, 782203500U, 780088465U, 777979150U,
    775875538U, 773777614U, 771685363U, 769598769U, 767517817U, 765442492U, 763372778U, 761308661U,
    759250125U, 757197155U, 755149737U, 753107854U, 751071493U, 749040637U, 747015274U, 744995386U,
    742980960U, 740971982U, 738968435U, 736970306U, 734977579U, 732990241U, 731008277U, 729031671U,
    727060411U, 725094480U, 723133865U, 721178552U, 719228525U, 717283772U, 715344277U, 713410026U,
    711481005U, 709557200U, 707638598U, 705725183U, 703816941U, 701913860U, 700015924U, 698123120U,
    696235434U, 694352853U, 692475362U, 690602947U, 688735596U, 686873293U, 685016026U, 683163781U,
    681316545U, 679474303U, 677637043U, 675804750U, 673977412U, 672155015U, 670337545U, 668524990U,
    666717336U, 664914570U, 663116678U, 661323648U, 659535466U, 657752119U, 655973594U, 654199878U,
    652430958U, 650666822U, 648907455U, 647152846U, 645402981U, 643657847U, 641917433U, 640181724U,
    638450708U, 636724373U, 635002706U, 633285695U, 631573326U, 629865587U, 628162466U, 626463950U,
    624770026U, 623080683U, 621395908U, 619715688U, 618040012U, 616368866U, 614702239U, 613040119U,
    611382493U, 609729349U, 608080675U, 606436459U, 604796689U, 603161352U, 601530438U, 599903933U,
    598281827U, 596664106U, 595050760U, 593441776U, 591837143U, 590236848U, 588640881U, 587049229U,
    585461881U, 583878825U, 582300049U, 580725543U, 579155293U, 577589290U, 576027521U, 574469975U,
    572916640U, 571367506U, 569822560U, 568281792U, 566745190U, 565212742U, 563684439U, 562160268U,
    560640218U, 559124278U, 557612438U, 556104685U, 554601009U, 553101399U, 551605844U, 550114332U,
    548626854U, 547143398U, 545663953U, 544188508U, 542717053U, 541249576U, 539786068U, 538326517U,
    536870912U, 535419243U};

/* 2^-y, y = k + f: the table gives 2^-f, the shift by k rounds to nearest.
 * quadratic adds the second difference of the table: the soil uses the
 * quadratic form (the map's kernels, tire_lssvm.c, theirs in
 * tire_exp_neg_q20). */
static uint32_t exp2_neg_table(uint32_t y_q24, bool quadratic)
{
    const uint32_t k = y_q24 >> TIRE_Q_EXP_ARG_FRAC;
    const uint32_t f = y_q24 & 0xFFFFFFU;
    const uint32_t idx = f >> 16U;
    const uint32_t fr = f & 0xFFFFU;
    const uint32_t hi = exp2_q30[idx];
    const uint32_t mid = exp2_q30[idx + 1U];
    /* the table's steps are below 2^22 */
    uint32_t v = hi - interp16(hi - mid, fr);
    if (quadratic) {
        const uint32_t second = (hi - mid) - (mid - exp2_q30[idx + 2U]); /* > 0, < 2^13 */
        v -= (second * second_weight(fr)) >> 16U;
    }
    uint32_t r = v;
    if (k >= 32U) {
        r = 0U; /* v < 2^31: the rounded shift below would give 0 too */
    } else if (k > 0U) {
        /* v <= 2^30 and half <= 2^30: the sum fits 32 bits */
        const uint32_t below = k - 1U;
        const uint32_t half = (uint32_t)1U << below;
        r = (v + half) >> k;
    } else {
        /* 2^-f itself */
    }
    return r;
}

uint32_t tire_exp2_neg_q(uint32_t y_q24)
{
    return exp2_neg_table(y_q24, false);
}

uint32_t tire_exp2_neg_fine_q(uint32_t y_q24)
{
    return exp2_neg_table(y_q24, true);
}

uint32_t tire_exp_neg_q(uint32_t t_q24)
{
    /* y = t log2 e = t + t (log2 e - 1) in Q24, below 31.8 for t < 22 */
    uint32_t r = 0U;
    if (t_q24 < Q_EXP_NEG_ZERO_T) {
        r = tire_exp2_neg_fine_q(t_q24 + tire_umulhi_round_q(t_q24, Q_LOG2E_MINUS1_Q32));
    }
    return r;
}

uint32_t tire_exp_neg_q20(uint32_t t_q24)
{
    /* y = t log2 e in Q24 (below 22 2^24 before the zero); 2^-f by the
     * quadratic form of exp2_neg_table in Horner order, 2^-f = hi - x (d + (1
     * - x) sec / 2) for x = fr 2^-16 (three products, w < 2^22); and one
     * rounded shift by the integer part and 30 - 20 (k + 10 <= 31) */
    uint32_t r = 0U;
    if (t_q24 < TIRE_Q_EXP_NEG_Q20_ZERO_T) {
        const uint32_t y = t_q24 + tire_umulhi_q(t_q24, Q_LOG2E_MINUS1_Q32);
        const uint32_t *p = &exp2_q30[(y >> 16U) & 0xFFU];
        const uint32_t fr = y & 0xFFFFU;
        const uint32_t d = p[0] - p[1];
        const uint32_t sec = d - (p[1] - p[2]); /* > 0, < 2^13 */
        const uint32_t w = d + (((0x10000U - fr) * sec) >> 17U);
        const uint32_t v = p[0] - interp16(w, fr);
        const uint32_t below = (y >> TIRE_Q_EXP_ARG_FRAC) + 9U;
        r = ((v >> below) + 1U) >> 1U;
    }
    return r;
}

int32_t tire_log2_q(uint32_t x, uint32_t frac)
{
    /* log2(1 + i/256) in Q30, i = 0..256 */
    static const uint32_t log2_q30[258] = {
        0U, 6039314U, 12055174U, 18047761U, 24017256U, 29963836U, 35887675U, 41788947U,
        47667823U, 53524472U, 59359063U, 65171760U, 70962728U, 76732128U, 82480119U, 88206862U,
        93912511U, 99597222U, 105261148U, 110904440U, 116527248U, 122129721U, 127712004U, 133274244U,
        138816582U, 144339162U, 149842124U, 155325606U, 160789745U, 166234679U, 171660541U, 177067464U,
        182455581U, 187825021U, 193175914U, 198508388U, 203822568U, 209118580U, 214396548U, 219656594U,
        224898839U, 230123404U, 235330407U, 240519966U, 245692198U, 250847218U, 255985140U, 261106077U,
        266210141U, 271297442U, 276368092U, 281422197U, 286459867U, 291481207U, 296486323U, 301475319U,
        306448299U, 311405366U, 316346620U, 321272163U, 326182095U, 331076513U, 335955515U, 340819199U,
        345667660U, 350500993U, 355319292U, 360122651U, 364911162U, 369684916U, 374444004U, 379188517U,
        383918542U, 388634168U, 393335482U, 398022572U, 402695523U, 407354420U, 411999347U, 416630388U,
        421247625U, 425851141U, 430441017U, 435017334U, 439580170U, 444129607U, 448665721U, 453188592U,
        457698295U, 462194908U, 466678506U, 471149164U, 475606957U, 480051959U, 484484242U, 488903880U,
        493310944U, 497705506U, 502087636U, 506457405U, 510814882U, 515160136U, 519493235U, 523814248U,
        528123241U, 532420281U, 536705435U, 540978767U, 545240343U, 549490228U, 553728485U, 557955178U,
        562170370U, 566374123U, 570566499U, 574747559U, 578917365U, 583075977U, 587223455U, 591359858U,
        595485245U, 599599675U, 603703206U, 607795895U, 611877800U, 615948977U, 620009483U, 624059373U,
        628098702U, 632127527U, 636145900U, 640153876U, 644151509U, 648138853U, 652115959U, 656082880U,
        660039669U, 663986377U, 667923055U, 671849754U, 675766525U, 679673418U, 683570481U, 687457766U,
        691335320U, 695203192U, 699061430U, 702910083U, 706749198U, 710578822U, 714399001U, 718209783U,
        722011213U, 725803337U, 729586201U, 733359850U, 737124328U, 740879680U, 744625951U, 748363183U,
        752091421U, 755810707U, 759521085U, 763222597U, 766915285U, 770599192U, 774274358U, 777940826U,
        781598637U, 785247830U, 788888448U, 792520529U, 796144114U, 799759243U, 803365955U, 806964289U,
        810554283U, 814135978U, 817709409U, 821274617U, 824831638U, 828380510U, 831921271U, 835453956U,
        838978604U, 842495250U, 846003931U, 849504683U, 852997541U, 856482542U, 859959719U, 863429109U,
        866890747U, 870344666U, 873790901U, 877229486U, 880660455U, 884083842U, 887499680U, 890908003U,
        894308843U, 897702233U, 901088206U, 904466794U, 907838029U, 911201944U, 914558569U, 917907937U,
        921250079U, 924585025U, 927912807U, 931233456U, 934547002U, 937853475U, 941152905U, 944445323U,
        947730758U, 951009239U, 954280797U, 957545460U, 960803257U, 964054218U, 967298370U, 970535742U,
        973766362U, 976990259U, 980207461U, 983417995U, 986621888U, 989819169U, 993009864U, 996194001U,
        999371606U, 1002542707U, 1005707329U, 1008865499U, 1012017244U, 1015162589U, 1018301561U, 1021434185U,
        1024560487U, 1027680492U, 1030794226U, 1033901713U, 1037002979U, 1040098049U, 1043186948U, 1046269699U,
        1049346328U, 1052416858U, 1055481314U, 1058539720U, 1061592099U, 1064638476U, 1067678873U, 1070713315U,
        1073741824U, 1076764424U};
    int32_t result = (int32_t)INT32_MIN;
    if (x > 0U) {
        const uint32_t z = tire_leading_zeros_q(x);
        const uint32_t m = x << z; /* [2^31, 2^32): 1.f with 31 bits of f */
        const uint32_t idx = (m >> 23U) & 0xFFU;
        const uint32_t fr = (m >> 7U) & 0xFFFFU;
        const uint32_t lo = log2_q30[idx];
        const uint32_t mid = log2_q30[idx + 1U];
        /* quadratic interpolation (log2 is concave: the second difference is
         * negative, below 2^15 in magnitude), and the 7 bits of m below fr
         * along the step's slope (d < 2^23: d 127 < 2^30) */
        const uint32_t d = mid - lo;
        const uint32_t second = d - (log2_q30[idx + 2U] - mid);
        const uint32_t below = (d * (m & 0x7FU)) >> 23U;
        const uint32_t frac_q30 = ((lo + interp16(d, fr)) + below) + ((second * second_weight(fr)) >> 16U); /* < 2^30 */
        const int32_t whole = (31 - (int32_t)z) - (int32_t)frac;
        const uint32_t frac_q26 = frac_q30 >> (30U - TIRE_Q_LOG_FRAC);
        const uint32_t one_q26 = 1UL << TIRE_Q_LOG_FRAC;
        result = (whole * (int32_t)one_q26) + (int32_t)frac_q26;
    }
    return result;
}

uint32_t tire_pow_unit_q(uint32_t x_q30, uint32_t n_q30)
{
    uint32_t r = 0U;
    if (x_q30 >= TIRE_Q_ONE) {
        r = TIRE_Q_ONE;
    } else if (x_q30 > 0U) {
        const int32_t log_x = tire_log2_q(x_q30, TIRE_Q_UNIT_FRAC); /* in [-30, 0) */
        const uint32_t minus_log = (uint32_t)(-log_x);              /* Q26, < 2^31 */
        r = tire_exp2_neg_fine_q(tire_umulhi_round_q(minus_log, n_q30)); /* Q26 Q30 2^-32 = Q24 */
    } else {
        /* 0^n = 0 */
    }
    return r;
}

/* a c 2^-31 for a < 2^32 and c < 2^16, at most 1 below the exact floor:
 * two 16 x 16 products. */
static uint32_t mul_small_q31(uint32_t a, uint32_t c)
{
    return (((a >> 16U) * c) + (((a & 0xFFFFU) * c) >> 16U)) >> 15U;
}

/* Q31 value v = base - minus + plus (as unsigned, v within [0, 2^31] up to
 * rounding) to Q30, rounded and clamped into [0, 1]. */
static int32_t unit_q30(uint32_t base, uint32_t minus, uint32_t plus)
{
    const uint32_t up = base + plus; /* < 2^31 + 2^26 */
    uint32_t v = 0U;
    if (up > minus) {
        v = up - minus;
    }
    const uint32_t c = (v > 0x80000000U) ? 0x80000000U : v;
    const uint32_t rounded = (c + 1U) >> 1U;
    return (int32_t)rounded;
}

void tire_sincos_q(int32_t theta_q29, int32_t *sin_q30, int32_t *cos_q30)
{
    /* sin(i pi/256) in Q31, i = 0..128; cos(i pi/256) is entry 128 - i */
    static const uint32_t sin_q31[129] = {
        0U, 26352928U, 52701887U, 79042909U, 105372028U, 131685278U, 157978697U, 184248325U,
        210490206U, 236700388U, 262874923U, 289009871U, 315101295U, 341145265U, 367137861U, 393075166U,
        418953276U, 444768294U, 470516330U, 496193509U, 521795963U, 547319836U, 572761285U, 598116479U,
        623381598U, 648552838U, 673626408U, 698598533U, 723465451U, 748223418U, 772868706U, 797397602U,
        821806413U, 846091463U, 870249095U, 894275671U, 918167572U, 941921200U, 965532978U, 988999351U,
        1012316784U, 1035481766U, 1058490808U, 1081340445U, 1104027237U, 1126547765U, 1148898640U, 1171076495U,
        1193077991U, 1214899813U, 1236538675U, 1257991320U, 1279254516U, 1300325060U, 1321199781U, 1341875533U,
        1362349204U, 1382617710U, 1402678000U, 1422527051U, 1442161874U, 1461579514U, 1480777044U, 1499751576U,
        1518500250U, 1537020244U, 1555308768U, 1573363068U, 1591180426U, 1608758157U, 1626093616U, 1643184191U,
        1660027308U, 1676620432U, 1692961062U, 1709046739U, 1724875040U, 1740443581U, 1755750017U, 1770792044U,
        1785567396U, 1800073849U, 1814309216U, 1828271356U, 1841958164U, 1855367581U, 1868497586U, 1881346202U,
        1893911494U, 1906191570U, 1918184581U, 1929888720U, 1941302225U, 1952423377U, 1963250501U, 1973781967U,
        1984016189U, 1993951625U, 2003586779U, 2012920201U, 2021950484U, 2030676269U, 2039096241U, 2047209133U,
        2055013723U, 2062508835U, 2069693342U, 2076566160U, 2083126254U, 2089372638U, 2095304370U, 2100920556U,
        2106220352U, 2111202959U, 2115867626U, 2120213651U, 2124240380U, 2127947206U, 2131333572U, 2134398966U,
        2137142927U, 2139565043U, 2141664948U, 2143442326U, 2144896910U, 2146028480U, 2146836866U, 2147321946U,
        2147483648U};
    uint32_t a = tire_abs_q(theta_q29);
    if (a > 0x7FFFFFFFU) {
        a = 0x7FFFFFFFU; /* theta = -4 rad: 1 LSB in, so that the shift below fits */
    }
    /* |theta| (2/pi) in Q30: the quadrant in the integer bits, then the
     * nearest table step a (7 bits) and the remainder r, |r| <= half a step */
    const uint32_t p = tire_umulhi_round_q(a << (TIRE_Q_UNIT_FRAC - TIRE_Q_ANGLE_FRAC), Q_TWO_OVER_PI_Q32);
    const uint32_t f = p & 0x3FFFFFFFU;
    const uint32_t idx = (f + 0x400000U) >> 23U; /* 0..128 */
    const uint32_t step = idx << 23U;
    const bool r_negative = f < step;
    uint32_t r = f - step; /* |r| <= 2^22 */
    if (r_negative) {
        r = step - f;
    }
    /* |b| = r pi/2 2^-30 rad in Q32, at most pi/512 */
    const uint32_t b = tire_umulhi_q(r << 9U, Q_TWO_PI_Q23);
    const uint32_t half_b2 = tire_umulhi_q(b, b) >> 2U; /* 1 - cos b in Q31, < 2^16; b^4/24 < 6e-11 left out */
    /* b^3/6 < 3.9e-8 needs few bits: 16-bit products of b in Q22 */
    const uint32_t b22 = b >> 10U;
    const uint32_t b2_q28 = (b22 * b22) >> 16U;
    const uint32_t b3_q34 = (b2_q28 * b22) >> 16U;
    const uint32_t sin_b = b - ((b3_q34 * Q_SIXTH_Q18) >> 20U); /* Q32; b^5/120 < 1e-13 left out */
    const uint32_t sa = sin_q31[idx];
    const uint32_t ca = sin_q31[128U - idx];
    /* sin(a +- b) = sin a cos b +- cos a sin b, cos(a +- b) = cos a cos b -+ sin a sin b */
    const uint32_t ca_sb = tire_umulhi_q(ca, sin_b);
    const uint32_t sa_sb = tire_umulhi_q(sa, sin_b);
    const uint32_t sa_hb = mul_small_q31(sa, half_b2);
    const uint32_t ca_hb = mul_small_q31(ca, half_b2);
    int32_t s = 0;
    int32_t c = 0;
    if (r_negative) {
        s = unit_q30(sa, sa_hb + ca_sb, 0U);
        c = unit_q30(ca, ca_hb, sa_sb);
    } else {
        s = unit_q30(sa, sa_hb, ca_sb);
        c = unit_q30(ca, ca_hb + sa_sb, 0U);
    }
    const uint32_t quadrant = p >> 30U; /* |theta| < 4 < 3 pi/2: never the fourth */
    int32_t sv = s;
    int32_t cv = c;
    if (quadrant == 1U) {
        sv = c;
        cv = -s;
    } else if (quadrant >= 2U) {
        sv = -s;
        cv = -c;
    } else {
        /* first quadrant */
    }
    *sin_q30 = ((theta_q29 < 0) ? -sv : sv);
    *cos_q30 = cv;
}

/* sqrt(x) = s 2^-e for x > 0 in UQ2.30, with s in [0.707, 1.414) in Q30
 * (within 6 LSB): the full relative precision at any magnitude of x. */
static uint32_t sqrt_norm(uint32_t x_q30, int32_t *e)
{
    /* 1 / sqrt(m) in Q30 at the middle of [i/16, (i+1)/16), i = 8..31:
     * within 3 % of 1/sqrt on its interval */
    static const uint32_t rsqrt_seed_q30[24] = {
        1473161629U, 1393471397U, 1325455684U, 1266516759U, 1214800200U, 1168942037U, 1127913670U, 1090922784U,
        1057347856U, 1026693558U, 998559613U, 972618566U, 948599586U, 926276469U, 905458609U, 885984104U,
        867714429U, 850530263U, 834328203U, 819018128U, 804521086U, 790767575U, 777696137U, 765252196U};
    /* x = m 4^-e with m in [0.5, 2) (Q30): even shifts keep sqrt exact in 2^-e */
    uint32_t m = x_q30;
    if (m >= 0x80000000U) {
        m >>= 2U;
        *e = -1;
    } else {
        const uint32_t z = tire_leading_zeros_q(m) - 1U; /* brings the top bit to 30 */
        const uint32_t pairs = z / 2U;             /* top bit to 30 or 29 */
        m <<= 2U * pairs;
        *e = (int32_t)pairs;
    }
    uint32_t r = rsqrt_seed_q30[(m >> 26U) - 8U];
    /* r <- r (3 - m r^2) / 2: the relative error e becomes about 1.5 e^2
     * (3e-2, 1.4e-3, 3e-6, then Q30 rounding) */
    for (uint32_t i = 0U; i < 3U; i++) {
        uint32_t r2 = tire_umulhi_q(r << 1U, r << 1U); /* Q30, <= 2 */
        if (r2 > 0x7FFFFFFFU) {
            r2 = 0x7FFFFFFFU; /* 2.0 exactly at m = 0.5: keeps r2 << 1 in range */
        }
        const uint32_t mr2 = tire_umulhi_q(m << 1U, r2 << 1U); /* Q30, near 1 */
        const uint32_t h = (3U * TIRE_Q_ONE) - mr2;                /* (3 - m r^2) in Q30 */
        r = tire_umulhi_q(r << 1U, h);                          /* Q31 Q30 2^-32: Q29 of r h, Q30 of r h / 2 */
    }
    return tire_umulhi_q(m << 1U, r << 1U); /* sqrt m = m / sqrt m, Q30 */
}

/* x 2^-sh rounded to nearest, for sh <= 31. */
static uint32_t shift_round(uint32_t x, uint32_t sh)
{
    return (sh == 0U) ? x : ((x >> sh) + ((x >> (sh - 1U)) & 1U));
}

uint32_t tire_sqrt_q(uint32_t x_q30)
{
    uint32_t result = 0U;
    if (x_q30 > 0U) {
        int32_t e = 0;
        const uint32_t s = sqrt_norm(x_q30, &e);
        if (e < 0) {
            result = s << 1U;
        } else {
            result = shift_round(s, (uint32_t)e);
        }
    }
    return result;
}

int32_t tire_acos_q(int32_t x_q30)
{
    /* atan(2^-i) in Q30, i = 0..15 */
    static const uint32_t atan_q30[Q_CORDIC_STEPS] = {
        843314857U, 497837829U, 263043837U, 133525159U, 67021687U, 33543516U, 16775851U, 8388437U,
        4194283U, 2097149U, 1048576U, 524288U, 262144U, 131072U, 65536U, 32768U};
    int32_t xc = x_q30;
    if (xc > (int32_t)TIRE_Q_ONE) {
        xc = (int32_t)TIRE_Q_ONE;
    } else if (xc < -(int32_t)TIRE_Q_ONE) {
        xc = -(int32_t)TIRE_Q_ONE;
    } else {
        /* in [-1, 1] */
    }
    /* 1 - x and 1 + x exactly (both in [0, 2], Q30, as unsigned) */
    const uint32_t one_minus = TIRE_Q_ONE - (uint32_t)xc;
    const uint32_t one_plus = TIRE_Q_ONE + (uint32_t)xc;
    int32_t half_angle = 0; /* t/2 in Q30 */
    if (one_minus < Q_ACOS_SERIES_MAX) {
        /* t = 2 asin(q), q = sqrt(d/2), d = 1 - x < 2^-3: asin(q) = q sum_k
         * c_k (q^2)^k with c_k = (2k)! / (4^k (k!)^2 (2k + 1)), to k = 6 (the
         * next term is below 6e-11 relative). d is exact and sqrt keeps its
         * relative precision, so t does too. */
        static const uint32_t asin_c_q32[6] = {715827883U, 322122547U, 191739611U,
                                              130489458U, 96087692U,  74529556U};
        if (one_minus > 0U) {
            int32_t e = 0;
            const uint32_t s = sqrt_norm(one_minus, &e); /* sqrt d = s 2^-e, e >= 2 here */
            const uint32_t q2_q32 = one_minus << 1U;      /* d / 2 in Q32, < 2^28 */
            uint32_t poly = asin_c_q32[5];
            for (uint32_t k = 5U; k > 0U; k--) {
                poly = asin_c_q32[k - 1U] + tire_umulhi_q(q2_q32, poly);
            }
            const uint32_t corr_q32 = tire_umulhi_q(q2_q32, poly);                  /* sum over k >= 1 */
            const uint32_t root2_s = tire_umulhi_q(s << 1U, Q_SQRT2_Q31);           /* sqrt 2 s in Q30 */
            const uint32_t t_q30 = root2_s + tire_umulhi_q(root2_s, corr_q32);       /* (1 + corr) */
            half_angle = (int32_t)shift_round(t_q30, (uint32_t)e + 1U); /* t 2^-e in Q29 = t/2 in Q30 */
        }
    } else {
        /* (sqrt(1 + x), sqrt(1 - x)) = sqrt 2 (cos(t/2), sin(t/2)): rotate it
         * onto the x axis; y is kept as magnitude and sign. */
        uint32_t vx = tire_sqrt_q(one_plus);
        uint32_t vy = tire_sqrt_q(one_minus);
        bool y_negative = false;
        for (uint32_t i = 0U; i < Q_CORDIC_STEPS; i++) {
            const uint32_t dx = shift_round(vy, i);
            const uint32_t dy = shift_round(vx, i);
            /* rotation by -sign(y) atan(2^-i): x += |y| 2^-i, y -= sign(y) x 2^-i */
            const int32_t step = (int32_t)atan_q30[i];
            half_angle += (y_negative ? -step : step);
            vx += dx;
            if (vy >= dy) {
                vy -= dy;
            } else {
                vy = dy - vy;
                y_negative = !y_negative;
            }
        }
        /* The angle left is below atan(2^-15): y / x, and x = K_16 sqrt 2 (the
         * vector's length times the gain), to 1e-14 rad. */
        const int32_t rest = (int32_t)tire_umulhi_q(vy, Q_CORDIC_INV_GAIN_Q32);
        half_angle += (y_negative ? -rest : rest);
    }
    return half_angle; /* t/2 in Q30 is t in Q29 */
}
