/* libsok3: reading and validating a scene file without the generator (sok3/scene_file.h).
 *
 * Three parts, each a port of what the generator (generator/scene.cpp) relies on:
 *   1. a TOML 1.0 reader following toml++ 3.3 (the generator's TOML library) in structure, so
 *      that syntax errors get its "LINE:COLUMN: Error while parsing SCOPE: REASON" messages,
 *      positions included (also for invalid UTF-8, which toml++ reports per 32-byte block).
 *      Not ported: hexadecimal floats (refused by toml++ as well), non-ASCII whitespace, the
 *      length limits of toml++'s digit buffers;
 *   2. an evaluator for exact expressions, following GiNaC 1.8's parser (the grammar, including
 *      its unary minus, which takes the rest of the expression: "2*-3+1" is 2*(-3+1), and its
 *      refusal of chained powers) and the generator's decimal rewriting; values are long
 *      double, and kept exact while they are small rationals a or a + b*Pi (a, b rational), so
 *      that GiNaC's exact results (sqrt(4) = 2, sin(Pi/6) = 1/2, asin(1) = 1/2*Pi, 0^0 undefined,
 *      tan(Pi/2) a pole, 1/sin(Pi) a division by zero) come out the same;
 *   3. load_scene()'s checks, in its order, with its messages.
 *
 * Where the generator computes exactly and this file cannot:
 *   - comparisons (I_i > 0, I_i > I_j, I_i + I_j >= I_k, eps_i = 1, dt > 0, t_end > 0) are exact
 *     while both sides are exact (rationals with numerator and denominator up to 2^62, 2^30
 *     without a 128-bit integer type, plus rational multiples of Pi); otherwise they are made in
 *     long double and a difference below SF_EQUAL_TOLERANCE * max(1, |a|, |b|) (about 7e-18)
 *     counts as equal (the generator: 50 digits and 1e-45). Distinct values that close are
 *     treated as equal ("1+1e-30" is a gain of 1 here), and values below the long double range
 *     are 0 ("1e-400" is not a positive dt here);
 *   - values in messages: exact values print as GiNaC prints them ("7/10", "1/2*Pi"); other
 *     values, and exact ones beyond 2^62, print as typed without blanks (GiNaC prints its
 *     canonical form: "2*cos(3/10)" for "cos(3/10)*2", "Pi^2" for "Pi*Pi", the digits of 2^100);
 *   - GiNaC's symbolic simplifications beyond those above (sqrt(-1)^2 = -1, sqrt(2)^2 = 2,
 *     exp(log(2)) = 2) are not made: a non-real intermediate makes the value non-real, other
 *     values are compared with the tolerance; intermediate results beyond the long double range
 *     overflow;
 *   - GiNaC's lexer quirks are not reproduced: "2exp(1)" is malformed here, GiNaC says "cannot
 *     evaluate ...: Illegal number syntax"; "sin()" is malformed here (the generator crashes);
 *   - the double of a value is the correctly rounded double for literals and for rationals with
 *     parts up to 2^53, otherwise the long double rounded to double (a double rounding).
 * A name longer than 127 bytes is refused (the generator accepts it).
 *
 * Errors unwind with longjmp to sok3_scene_file_read(); all memory comes from one arena freed
 * there. The library never prints or exits. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sok3/scene_file.h"

/* ---------------------------------------------------------------------------------------------
 * Context: message, arena, error exit */

typedef struct sf_block {
    struct sf_block *next;
    size_t used, cap;
    max_align_t data[];
} sf_block;

typedef struct sf_ctx {
    const char *path;
    char *msg;
    size_t msg_size, msg_len;
    jmp_buf jump;
    int status;
    sf_block *arena;
    unsigned char *file; /* the file's bytes (malloc) */
    /* TOML reader: the current code point and positions (1-based, columns in code points) */
    const unsigned char *src;
    size_t len, pos, cplen;
    unsigned long cp;
    long line, col, pline, pcol;
    size_t cpi;       /* index of the current code point */
    size_t bad_index; /* the code point at which the UTF-8 error shows (SIZE_MAX: none) */
    long bad_line, bad_col;
    const char *bad_what;
    const char *scope;
    int depth;
} sf_ctx;

static void m_put(sf_ctx *c, const char *s, size_t n)
{
    if (!c->msg || c->msg_size == 0) return;
    size_t room = c->msg_size - 1 - c->msg_len;
    if (n > room) n = room;
    memcpy(c->msg + c->msg_len, s, n);
    c->msg_len += n;
    c->msg[c->msg_len] = '\0';
}

static void m_str(sf_ctx *c, const char *s) { m_put(c, s, strlen(s)); }

static void m_long(sf_ctx *c, long v)
{
    char b[32];
    snprintf(b, sizeof b, "%ld", v);
    m_str(c, b);
}

/* The generator's quote(): the user's text in double quotes, escaped to stay on one line. */
static void m_quote(sf_ctx *c, const char *s, size_t n)
{
    m_str(c, "\"");
    for (size_t i = 0; i < n; ++i) {
        unsigned char ch = (unsigned char)s[i];
        switch (ch) {
        case '"': m_str(c, "\\\""); break;
        case '\\': m_str(c, "\\\\"); break;
        case '\n': m_str(c, "\\n"); break;
        case '\t': m_str(c, "\\t"); break;
        case '\r': m_str(c, "\\r"); break;
        default:
            if (ch < 0x20 || ch == 0x7f) {
                char b[8];
                snprintf(b, sizeof b, "\\x%02x", ch);
                m_str(c, b);
            } else {
                m_put(c, (const char *)&s[i], 1);
            }
        }
    }
    m_str(c, "\"");
}

static _Noreturn void sf_exit(sf_ctx *c, int status)
{
    c->status = status;
    longjmp(c->jump, 1);
}

/* "PATH: KEY: " */
static void m_key(sf_ctx *c, const char *key)
{
    c->msg_len = 0;
    if (c->msg && c->msg_size) c->msg[0] = '\0';
    m_str(c, c->path);
    m_str(c, ": ");
    m_str(c, key);
    m_str(c, ": ");
}

/* "PATH: KEY: " followed by the NULL-terminated pieces. */
static _Noreturn void fail(sf_ctx *c, int status, const char *key, ...)
{
    m_key(c, key);
    va_list ap;
    va_start(ap, key);
    for (const char *s = va_arg(ap, const char *); s; s = va_arg(ap, const char *)) m_str(c, s);
    va_end(ap);
    sf_exit(c, status);
}

static _Noreturn void out_of_memory(sf_ctx *c)
{
    c->msg_len = 0;
    m_str(c, c->path);
    m_str(c, ": out of memory");
    sf_exit(c, SOK3_EINVAL);
}

static void *sf_alloc(sf_ctx *c, size_t n)
{
    if (n > SIZE_MAX / 4) out_of_memory(c);
    n = (n + sizeof(max_align_t) - 1) / sizeof(max_align_t) * sizeof(max_align_t);
    if (!c->arena || c->arena->cap - c->arena->used < n) {
        size_t cap = n > 16384 ? n : 16384;
        sf_block *b = malloc(sizeof *b + cap);
        if (!b) out_of_memory(c);
        b->next = c->arena;
        b->used = 0;
        b->cap = cap;
        c->arena = b;
    }
    void *p = (char *)c->arena->data + c->arena->used;
    c->arena->used += n;
    return p;
}

/* Grow an arena array of *cap elements of size `size` to hold at least need. */
static void *sf_grow(sf_ctx *c, void *p, size_t *cap, size_t count, size_t size)
{
    if (count < *cap) return p;
    size_t ncap = *cap ? *cap * 2 : 4;
    if (ncap > SIZE_MAX / 4 / size) out_of_memory(c);
    void *q = sf_alloc(c, ncap * size);
    if (count) memcpy(q, p, count * size);
    *cap = ncap;
    return q;
}

/* A growable byte string in the arena. */
typedef struct sf_buf {
    char *s;
    size_t len, cap;
} sf_buf;

static void buf_put(sf_ctx *c, sf_buf *b, const char *s, size_t n)
{
    if (n > SIZE_MAX / 4 || b->len > SIZE_MAX / 4) out_of_memory(c);
    size_t need = b->len + n + 1;
    if (need > b->cap) {
        size_t ncap = b->cap > 16 ? 2 * b->cap : 32;
        if (ncap < need) ncap = need;
        char *q = sf_alloc(c, ncap);
        if (b->len) memcpy(q, b->s, b->len);
        b->s = q;
        b->cap = ncap;
    }
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

/* ---------------------------------------------------------------------------------------------
 * 1. TOML */

enum { N_STRING, N_INTEGER, N_FLOAT, N_BOOLEAN, N_DATE, N_TIME, N_DATE_TIME, N_ARRAY, N_TABLE };

typedef struct sf_node sf_node;
typedef struct sf_entry {
    const char *key;
    size_t klen;
    long line, col; /* where the key (segment) begins */
    sf_node *val;
} sf_entry;

struct sf_node {
    int type;
    const char *str; /* N_STRING: bytes (NUL-terminated, may contain NULs) */
    size_t slen;
    long long i; /* N_INTEGER */
    double f;    /* N_FLOAT */
    sf_node **items;
    size_t n, cap; /* N_ARRAY */
    sf_entry *ent;
    size_t nent, capent;                   /* N_TABLE */
    int is_inline, is_implicit, is_dotted; /* N_TABLE: how it was made */
    int is_table_array;                    /* N_ARRAY: made by [[...]] headers */
};

/* toml++'s names of the node types (for its messages) and the generator's (type_name()). */
static const char *toml_type_name(const sf_node *n)
{
    static const char *const names[] = {"string", "integer",   "floating-point", "boolean", "date",
                                        "time",   "date-time", "array",          "table"};
    return names[n->type];
}

static const char *gen_type_name(const sf_node *n)
{
    static const char *const names[] = {"string", "integer",   "float", "boolean", "date",
                                        "time",   "date-time", "array", "table"};
    return names[n->type];
}

static sf_node *node_new(sf_ctx *c, int type)
{
    sf_node *n = sf_alloc(c, sizeof *n);
    memset(n, 0, sizeof *n);
    n->type = type;
    return n;
}

static sf_entry *table_find(const sf_node *t, const char *key, size_t klen)
{
    for (size_t i = 0; i < t->nent; ++i)
        if (t->ent[i].klen == klen && memcmp(t->ent[i].key, key, klen) == 0) return &t->ent[i];
    return NULL;
}

static const sf_node *table_get(const sf_node *t, const char *key)
{
    const sf_entry *e = t ? table_find(t, key, strlen(key)) : NULL;
    return e ? e->val : NULL;
}

static sf_entry *table_add(sf_ctx *c, sf_node *t, const char *key, size_t klen, long line, long col, sf_node *val)
{
    t->ent = sf_grow(c, t->ent, &t->capent, t->nent, sizeof *t->ent);
    sf_entry *e = &t->ent[t->nent++];
    e->key = key;
    e->klen = klen;
    e->line = line;
    e->col = col;
    e->val = val;
    return e;
}

/* -- the code point reader -- */

#define END ((const char *)NULL)
#define T_EOF(c) ((c)->pos >= (c)->len)

static _Noreturn void syntax_at(sf_ctx *c, long line, long col, ...);

/* toml++ decodes its input in blocks of 32 bytes, and reports an invalid UTF-8 sequence when
 * the parser first reads from the block that holds it, at the position of the last good code
 * point of that block (or where its first code point would be). This pass finds that code
 * point and position; load() reports the error when the parser gets there. */
static void utf8_scan(sf_ctx *c, size_t begin)
{
    c->bad_index = SIZE_MAX;
    size_t cps = 0;
    long next_line = 1, next_col = 1, last_line = 1, last_col = 1;
    int need = 0;
    unsigned lo = 0x80, hi = 0xbf;
    for (size_t block = begin; block < c->len; block += 32) {
        size_t first = cps, end = block + 32 < c->len ? block + 32 : c->len;
        int had = 0;
        for (size_t i = block; i < end; ++i) {
            unsigned b = c->src[i];
            int ok = 1, done = 0;
            if (need == 0) {
                lo = 0x80, hi = 0xbf;
                if (b < 0x80)
                    done = 1;
                else if (b >= 0xc2 && b <= 0xdf)
                    need = 1;
                else if (b == 0xe0)
                    need = 2, lo = 0xa0;
                else if ((b >= 0xe1 && b <= 0xec) || b == 0xee || b == 0xef)
                    need = 2;
                else if (b == 0xed)
                    need = 2, hi = 0x9f;
                else if (b == 0xf0)
                    need = 3, lo = 0x90;
                else if (b >= 0xf1 && b <= 0xf3)
                    need = 3;
                else if (b == 0xf4)
                    need = 3, hi = 0x8f;
                else
                    ok = 0;
            } else if (b >= lo && b <= hi) {
                lo = 0x80, hi = 0xbf;
                done = --need == 0;
            } else {
                ok = 0;
            }
            if (!ok || (i + 1 == c->len && need)) {
                c->bad_index = first;
                c->bad_line = had ? last_line : next_line;
                c->bad_col = had ? last_col : next_col;
                c->bad_what = ok ? "Encountered EOF during incomplete utf-8 code point sequence"
                                 : "Encountered invalid utf-8 sequence";
                return;
            }
            if (done) {
                last_line = next_line;
                last_col = next_col;
                had = 1;
                ++cps;
                if (b == '\n') {
                    ++next_line;
                    next_col = 1;
                } else {
                    ++next_col;
                }
            }
        }
    }
}

/* Decode the code point at c->pos. */
static void load(sf_ctx *c)
{
    if (c->cpi == c->bad_index) {
        c->msg_len = 0;
        m_str(c, c->path);
        m_str(c, ":");
        m_long(c, c->bad_line);
        m_str(c, ":");
        m_long(c, c->bad_col);
        m_str(c, ": ");
        m_str(c, c->bad_what);
        sf_exit(c, SOK3_EINVAL);
    }
    if (T_EOF(c)) return;
    const unsigned char *s = c->src + c->pos;
    unsigned long v = s[0];
    size_t n = 1;
    if (v >= 0xf0)
        n = 4, v &= 0x07;
    else if (v >= 0xe0)
        n = 3, v &= 0x0f;
    else if (v >= 0xc0)
        n = 2, v &= 0x1f;
    for (size_t i = 1; i < n; ++i) v = (v << 6) | (s[i] & 0x3f);
    c->cp = v;
    c->cplen = n;
}

static void advance(sf_ctx *c)
{
    c->pline = c->line;
    c->pcol = c->col;
    if (c->cp == '\n') {
        ++c->line;
        c->col = 1;
    } else {
        ++c->col;
    }
    c->pos += c->cplen;
    ++c->cpi;
    load(c);
}

typedef struct sf_mark {
    size_t pos, cplen, cpi;
    unsigned long cp;
    long line, col, pline, pcol;
} sf_mark;

static sf_mark mark(const sf_ctx *c)
{
    sf_mark m = {c->pos, c->cplen, c->cpi, c->cp, c->line, c->col, c->pline, c->pcol};
    return m;
}

static void reset(sf_ctx *c, sf_mark m)
{
    c->pos = m.pos;
    c->cplen = m.cplen;
    c->cpi = m.cpi;
    c->cp = m.cp;
    c->line = m.line;
    c->col = m.col;
    c->pline = m.pline;
    c->pcol = m.pcol;
}

/* toml++'s to_sv(codepoint): control characters escaped, EOF empty. */
static void cp_text(const sf_ctx *c, char out[8])
{
    static const char *const esc[32] = {"\\u0000", "\\u0001", "\\u0002", "\\u0003", "\\u0004", "\\u0005", "\\u0006",
                                        "\\u0007", "\\b",     "\\t",     "\\n",     "\\u000B", "\\f",     "\\r",
                                        "\\u000E", "\\u000F", "\\u0010", "\\u0011", "\\u0012", "\\u0013", "\\u0014",
                                        "\\u0015", "\\u0016", "\\u0017", "\\u0018", "\\u0019", "\\u001A", "\\u001B",
                                        "\\u001C", "\\u001D", "\\u001E", "\\u001F"};
    if (T_EOF(c)) {
        out[0] = '\0';
    } else if (c->cp < 0x20) {
        strcpy(out, esc[c->cp]);
    } else if (c->cp == 0x7f) {
        strcpy(out, "\\u007F");
    } else {
        memcpy(out, c->src + c->pos, c->cplen);
        out[c->cplen] = '\0';
    }
}

/* "PATH:LINE:COL: Error while parsing SCOPE: " followed by the NULL-terminated pieces. */
static void syntax_msg(sf_ctx *c, long line, long col, va_list ap)
{
    c->msg_len = 0;
    if (c->msg && c->msg_size) c->msg[0] = '\0';
    m_str(c, c->path);
    m_str(c, ":");
    m_long(c, line);
    m_str(c, ":");
    m_long(c, col);
    m_str(c, ": Error while parsing ");
    m_str(c, c->scope);
    m_str(c, ": ");
    for (const char *s = va_arg(ap, const char *); s; s = va_arg(ap, const char *)) m_str(c, s);
}

static _Noreturn void syntax_at(sf_ctx *c, long line, long col, ...)
{
    va_list ap;
    va_start(ap, col);
    syntax_msg(c, line, col, ap);
    va_end(ap);
    sf_exit(c, SOK3_EINVAL);
}

/* toml++ does not name the key when a dotted key redefines a value; the generator's
 * syntax_error() then adds it, read from the source line from the column to the '=' (the
 * column taken as a byte index into the line, as there). */
static _Noreturn void dotted_redefinition(sf_ctx *c, long line, long col, const char *type)
{
    c->msg_len = 0;
    m_str(c, c->path);
    m_str(c, ":");
    m_long(c, line);
    m_str(c, ":");
    m_long(c, col);
    m_str(c, ": Error while parsing ");
    m_str(c, c->scope);
    m_str(c, ": cannot redefine existing ");
    m_str(c, type);
    m_str(c, " as dotted key-value pair");
    const char *t = (const char *)c->src, *end = t + c->len;
    for (long l = 1; l < line && t < end; ++l) {
        const char *nl = memchr(t, '\n', (size_t)(end - t));
        t = nl ? nl + 1 : end;
    }
    const char *nl = memchr(t, '\n', (size_t)(end - t));
    size_t n = nl ? (size_t)(nl - t) : (size_t)(end - t);
    if (col >= 1 && (size_t)col <= n) {
        sf_buf key = {0};
        char q = 0;
        for (size_t i = (size_t)col - 1; i < n; ++i) {
            char ch = t[i];
            if (!q && ch == '=') break;
            if (!q && (ch == '"' || ch == '\''))
                q = ch;
            else if (ch == q)
                q = 0;
            buf_put(c, &key, &ch, 1);
        }
        size_t b = 0, e = key.len;
        while (b < e && (key.s[b] == ' ' || key.s[b] == '\t')) ++b;
        while (e > b && (key.s[e - 1] == ' ' || key.s[e - 1] == '\t')) --e;
        if (b < e) {
            m_str(c, " (key ");
            m_quote(c, key.s + b, e - b);
            m_str(c, ")");
        }
    }
    sf_exit(c, SOK3_EINVAL);
}

/* toml++'s current_position(1): the current code point, or one past the last at EOF. */
#define HERE(c) (T_EOF(c) ? (c)->pline : (c)->line), (T_EOF(c) ? (c)->pcol + 1 : (c)->col)
#define SYNTAX(c, ...) syntax_at((c), HERE(c), __VA_ARGS__, END)
#define SAW(c, what)                                                                                                   \
    do {                                                                                                               \
        char saw_[8];                                                                                                  \
        cp_text((c), saw_);                                                                                            \
        SYNTAX((c), what, saw_, "'");                                                                                  \
    } while (0)

static void need_more(sf_ctx *c)
{
    if (T_EOF(c)) SYNTAX(c, "encountered end-of-file");
}

static void advance_more(sf_ctx *c)
{
    advance(c);
    need_more(c);
}

static int is_ws(unsigned long v) { return v == ' ' || v == '\t'; }
static int is_digit(unsigned long v) { return v >= '0' && v <= '9'; }
static int is_alpha(unsigned long v) { return (v >= 'a' && v <= 'z') || (v >= 'A' && v <= 'Z'); }
static int is_bare(unsigned long v) { return is_alpha(v) || is_digit(v) || v == '_' || v == '-'; }
static int is_quote(unsigned long v) { return v == '"' || v == '\''; }
static int is_control(unsigned long v) { return v <= 0x1f || v == 0x7f; }
static int is_nontab_control(unsigned long v) { return (v <= 0x1f && v != '\t') || v == 0x7f; }
static int is_terminator(unsigned long v)
{
    return is_ws(v) || v == '\n' || v == '\r' || v == '\v' || v == '\f' || v == ']' || v == '}' || v == ',' || v == '#';
}
static int is_hex(unsigned long v) { return is_digit(v) || (v >= 'a' && v <= 'f') || (v >= 'A' && v <= 'F'); }

static int consume_ws(sf_ctx *c)
{
    int any = 0;
    while (!T_EOF(c) && is_ws(c->cp)) {
        any = 1;
        advance(c);
    }
    return any;
}

static int consume_line_break(sf_ctx *c)
{
    if (T_EOF(c)) return 0;
    if (c->cp == '\v' || c->cp == '\f')
        SYNTAX(c, "vertical tabs '\\v' and form-feeds '\\f' are not legal line breaks in TOML");
    if (c->cp == '\r') {
        advance(c);
        if (T_EOF(c)) SYNTAX(c, "expected '\\n' after '\\r', saw EOF");
        if (c->cp != '\n') SAW(c, "expected '\\n' after '\\r', saw '");
    } else if (c->cp != '\n') {
        return 0;
    }
    advance(c);
    return 1;
}

static int consume_comment(sf_ctx *c)
{
    if (T_EOF(c) || c->cp != '#') return 0;
    const char *saved = c->scope;
    c->scope = "comment";
    advance(c);
    while (!T_EOF(c)) {
        if (consume_line_break(c)) break;
        if (is_nontab_control(c->cp))
            SYNTAX(c, "control characters other than TAB (U+0009) are explicitly prohibited in comments");
        advance(c);
    }
    c->scope = saved;
    return 1;
}

static void put_utf8(sf_ctx *c, sf_buf *b, unsigned long v)
{
    char u[4];
    size_t n;
    if (v < 0x80) {
        u[0] = (char)v;
        n = 1;
    } else if (v < 0x800) {
        u[0] = (char)(0xc0 | (v >> 6));
        u[1] = (char)(0x80 | (v & 0x3f));
        n = 2;
    } else if (v < 0x10000) {
        u[0] = (char)(0xe0 | (v >> 12));
        u[1] = (char)(0x80 | ((v >> 6) & 0x3f));
        u[2] = (char)(0x80 | (v & 0x3f));
        n = 3;
    } else {
        u[0] = (char)(0xf0 | (v >> 18));
        u[1] = (char)(0x80 | ((v >> 12) & 0x3f));
        u[2] = (char)(0x80 | ((v >> 6) & 0x3f));
        u[3] = (char)(0x80 | (v & 0x3f));
        n = 4;
    }
    buf_put(c, b, u, n);
}

static void put_cp(sf_ctx *c, sf_buf *b) { buf_put(c, b, (const char *)c->src + c->pos, c->cplen); }

static int is_vertical(unsigned long v) { return v >= '\n' && v <= '\r'; }

/* toml++'s closing-delimiter handling in multi-line strings: 1 or 2 quotes are content, 3 end
 * the string, 4 or 5 end it after 1 or 2 quotes of content. Returns 1 at the end. */
static int multi_line_close(sf_ctx *c, sf_buf *out, unsigned long q)
{
    int n = 1;
    for (int look = 0; look < 4;) {
        advance(c);
        ++look;
        if (!T_EOF(c) && c->cp == q)
            ++n;
        else
            break;
    }
    char qs[2] = {(char)q, (char)q};
    switch (n) {
    case 1: buf_put(c, out, qs, 1); return 0;
    case 2: buf_put(c, out, qs, 2); return 0;
    case 3: return 1;
    case 4: buf_put(c, out, qs, 1); return 1;
    default:
        buf_put(c, out, qs, 2);
        advance(c);
        return 1;
    }
}

/* A basic string; the current code point is the (last) opening quote. */
static void parse_basic_string(sf_ctx *c, sf_buf *out, int multi)
{
    const char *saved = c->scope;
    c->scope = "string";
    advance_more(c);
    if (multi) {
        consume_line_break(c);
        need_more(c);
    }
    int escaped = 0, skipping = 0;
    for (;;) {
        if (T_EOF(c)) SYNTAX(c, "encountered end-of-file");
        if (escaped) {
            escaped = 0;
            if (multi && (is_ws(c->cp) || is_vertical(c->cp))) {
                consume_ws(c);
                if (!consume_line_break(c))
                    SYNTAX(c, "line-ending backslashes must be the last non-whitespace character on the line");
                skipping = 1;
                continue;
            }
            int skip = 1;
            switch (c->cp) {
            case 'b': buf_put(c, out, "\b", 1); break;
            case 'f': buf_put(c, out, "\f", 1); break;
            case 'n': buf_put(c, out, "\n", 1); break;
            case 'r': buf_put(c, out, "\r", 1); break;
            case 't': buf_put(c, out, "\t", 1); break;
            case '"': buf_put(c, out, "\"", 1); break;
            case '\\': buf_put(c, out, "\\", 1); break;
            case 'e': SYNTAX(c, "escape sequence '\\e' is not supported in TOML 1.0.0 and earlier");
            case 'x': SYNTAX(c, "escape sequence '\\x' is not supported in TOML 1.0.0 and earlier");
            case 'u':
            case 'U': {
                const char *s2 = c->scope;
                c->scope = "unicode scalar sequence";
                int digits = c->cp == 'U' ? 8 : 4;
                advance_more(c);
                skip = 0;
                unsigned long v = 0;
                for (int k = 0; k < digits; ++k) {
                    need_more(c);
                    if (!is_hex(c->cp)) SAW(c, "expected hex digit, saw '");
                    unsigned long d = c->cp <= '9' ? c->cp - '0' : (c->cp | 0x20) - 'a' + 10;
                    v = v * 16 + d;
                    advance(c);
                }
                if (v >= 0xd800 && v <= 0xdfff)
                    SYNTAX(c, "unicode surrogates (U+D800 - U+DFFF) are explicitly prohibited");
                if (v > 0x10ffff) SYNTAX(c, "values greater than U+10FFFF are invalid");
                put_utf8(c, out, v);
                c->scope = s2;
                break;
            }
            default: SAW(c, "unknown escape sequence '\\");
            }
            if (skip) advance_more(c);
        } else {
            if (c->cp == '"') {
                if (multi) {
                    if (multi_line_close(c, out, '"')) break;
                    skipping = 0;
                    continue;
                }
                advance(c);
                break;
            }
            if (c->cp == '\\') {
                advance_more(c);
                skipping = 0;
                escaped = 1;
                continue;
            }
            if (multi && is_vertical(c->cp)) {
                consume_line_break(c);
                if (!skipping) buf_put(c, out, "\n", 1);
                continue;
            }
            if (is_nontab_control(c->cp))
                SYNTAX(c, "unescaped control characters other than TAB (U+0009) are explicitly prohibited");
            if (!multi || !skipping || !is_ws(c->cp)) {
                skipping = 0;
                put_cp(c, out);
            }
            advance(c);
        }
    }
    c->scope = saved;
}

static void parse_literal_string(sf_ctx *c, sf_buf *out, int multi)
{
    const char *saved = c->scope;
    c->scope = "literal string";
    advance_more(c);
    if (multi) {
        consume_line_break(c);
        need_more(c);
    }
    for (;;) {
        if (T_EOF(c)) SYNTAX(c, "encountered end-of-file");
        if (c->cp == '\'') {
            if (multi) {
                if (multi_line_close(c, out, '\'')) break;
                continue;
            }
            advance(c);
            break;
        }
        if (multi && is_vertical(c->cp)) {
            consume_line_break(c);
            buf_put(c, out, "\n", 1);
            continue;
        }
        if (is_nontab_control(c->cp)) SYNTAX(c, "control characters other than TAB (U+0009) are explicitly prohibited");
        put_cp(c, out);
        advance(c);
    }
    c->scope = saved;
}

/* A string (the current code point is a quote); *multi tells a multi-line one. */
static void parse_string(sf_ctx *c, sf_buf *out, int *multi)
{
    const char *saved = c->scope;
    c->scope = "string";
    sf_mark start = mark(c);
    unsigned long first = c->cp;
    advance_more(c);
    unsigned long second = c->cp;
    advance(c);
    *multi = 0;
    out->len = 0;
    buf_put(c, out, "", 0);
    if (T_EOF(c)) {
        if (second != first) SYNTAX(c, "encountered end-of-file");
        c->scope = saved;
        return;
    }
    if (first == second && second == c->cp) {
        *multi = 1;
    } else {
        reset(c, start);
    }
    if (first == '\'')
        parse_literal_string(c, out, *multi);
    else
        parse_basic_string(c, out, *multi);
    c->scope = saved;
}

/* A key: its segments, their positions, and the key as typed without blanks (toml++'s
 * "recording", used in its redefinition messages). */
typedef struct sf_key {
    size_t n, cap;
    struct sf_seg {
        const char *s;
        size_t len;
        long line, col;
    } * seg;
    sf_buf text;
} sf_key;

static void parse_key(sf_ctx *c, sf_key *k)
{
    const char *saved = c->scope;
    c->scope = "key";
    k->n = 0;
    k->text.len = 0;
    for (;;) {
        long line = c->line, col = c->col;
        sf_buf seg = {0};
        size_t raw_begin = c->pos;
        if (is_bare(c->cp)) {
            while (!T_EOF(c) && is_bare(c->cp)) {
                put_cp(c, &seg);
                advance(c);
            }
            if (!seg.s) buf_put(c, &seg, "", 0);
        } else if (is_quote(c->cp)) {
            int multi;
            parse_string(c, &seg, &multi);
            if (multi)
                syntax_at(c, line, col, "multi-line strings are prohibited in ", k->n ? "dotted " : "", "keys", END);
        } else {
            SAW(c, "expected bare key starting character or string delimiter, saw '");
        }
        if (k->n) buf_put(c, &k->text, ".", 1);
        buf_put(c, &k->text, (const char *)c->src + raw_begin, c->pos - raw_begin);
        consume_ws(c);
        k->seg = sf_grow(c, k->seg, &k->cap, k->n, sizeof *k->seg);
        struct sf_seg *sg = &k->seg[k->n++];
        sg->s = seg.s;
        sg->len = seg.len;
        sg->line = line;
        sg->col = col;
        if (T_EOF(c) || c->cp != '.') break;
        advance_more(c);
        consume_ws(c);
        need_more(c);
    }
    c->scope = saved;
}

static sf_node *parse_value(sf_ctx *c);

static void kvp(sf_ctx *c, sf_node *t)
{
    const char *saved = c->scope;
    c->scope = "key-value pair";
    sf_key k = {0};
    parse_key(c, &k);
    consume_ws(c);
    need_more(c);
    if (c->cp != '=') SAW(c, "expected '=', saw '");
    advance_more(c);
    consume_ws(c);
    need_more(c);
    if (is_terminator(c->cp)) SAW(c, "expected value, saw '");
    for (size_t i = 0; i + 1 < k.n; ++i) {
        sf_entry *e = table_find(t, k.seg[i].s, k.seg[i].len);
        if (e) {
            sf_node *p = e->val;
            if (p->type != N_TABLE || !(p->is_dotted || p->is_implicit))
                dotted_redefinition(c, k.seg[i].line, k.seg[i].col, toml_type_name(p));
            t = p;
        } else {
            sf_node *p = node_new(c, N_TABLE);
            p->is_dotted = 1;
            table_add(c, t, k.seg[i].s, k.seg[i].len, k.seg[i].line, k.seg[i].col, p);
            t = p;
        }
    }
    const struct sf_seg *last = &k.seg[k.n - 1];
    sf_entry *e = table_find(t, last->s, last->len);
    if (e) SYNTAX(c, "cannot redefine existing ", toml_type_name(e->val), " '", k.text.s, "'");
    sf_node *v = parse_value(c);
    table_add(c, t, last->s, last->len, last->line, last->col, v);
    c->scope = saved;
}

static sf_node *parse_array(sf_ctx *c)
{
    const char *saved = c->scope;
    c->scope = "array";
    advance_more(c);
    sf_node *a = node_new(c, N_ARRAY);
    int prev = 0; /* 0 none, 1 comma, 2 value */
    for (;;) {
        while (consume_ws(c) || consume_line_break(c) || consume_comment(c)) {
        }
        need_more(c);
        if (c->cp == ',') {
            if (prev != 2) SYNTAX(c, "expected value or closing ']', saw comma");
            prev = 1;
            advance_more(c);
            continue;
        }
        if (c->cp == ']') {
            advance(c);
            break;
        }
        if (prev == 2) SAW(c, "expected comma or closing ']', saw '");
        prev = 2;
        sf_node *v = parse_value(c);
        a->items = sf_grow(c, a->items, &a->cap, a->n, sizeof *a->items);
        a->items[a->n++] = v;
    }
    c->scope = saved;
    return a;
}

static sf_node *parse_inline_table(sf_ctx *c)
{
    const char *saved = c->scope;
    c->scope = "inline table";
    advance_more(c);
    sf_node *t = node_new(c, N_TABLE);
    t->is_inline = 1;
    int prev = 0; /* 0 none, 1 comma, 2 kvp */
    for (;;) {
        consume_ws(c);
        need_more(c);
        if (c->cp == ',') {
            if (prev != 2) SYNTAX(c, "expected key-value pair or closing '}', saw comma");
            prev = 1;
            advance_more(c);
        } else if (c->cp == '}') {
            if (prev == 1) SYNTAX(c, "expected key-value pair, saw closing '}' (dangling comma)");
            advance(c);
            break;
        } else if (is_quote(c->cp) || is_bare(c->cp)) {
            if (prev == 2) SAW(c, "expected comma or closing '}', saw '");
            prev = 2;
            kvp(c, t);
        } else {
            SAW(c, "expected key or closing '}', saw '");
        }
    }
    c->scope = saved;
    return t;
}

/* Expect the exact sequence seq (booleans, inf, nan); on a mismatch report what was read. */
static void expect_word(sf_ctx *c, const char *seq, const char *what)
{
    size_t begin = c->pos;
    for (const char *p = seq; *p; ++p) {
        need_more(c);
        if (c->cp != (unsigned char)*p) {
            sf_buf rec = {0};
            buf_put(c, &rec, (const char *)c->src + begin, c->pos + c->cplen - begin);
            SYNTAX(c, "expected '", what, "', saw '", rec.s, "'");
        }
        advance(c);
    }
    if (!T_EOF(c) && !is_terminator(c->cp)) SAW(c, "expected value-terminator, saw '");
}

static sf_node *parse_boolean(sf_ctx *c)
{
    const char *saved = c->scope;
    c->scope = "boolean";
    sf_node *n = node_new(c, N_BOOLEAN);
    int t = c->cp == 't' || c->cp == 'T';
    expect_word(c, t ? "true" : "false", t ? "true" : "false");
    c->scope = saved;
    return n;
}

static sf_node *parse_inf_or_nan(sf_ctx *c)
{
    const char *saved = c->scope;
    c->scope = "floating-point";
    size_t begin = c->pos;
    int negative = c->cp == '-';
    if (c->cp == '-' || c->cp == '+') advance_more(c);
    int inf = c->cp == 'i' || c->cp == 'I';
    const char *seq = inf ? "inf" : "nan";
    for (const char *p = seq; *p; ++p) {
        need_more(c);
        if (c->cp != (unsigned char)*p) {
            sf_buf rec = {0};
            buf_put(c, &rec, (const char *)c->src + begin, c->pos + c->cplen - begin);
            SYNTAX(c, "expected '", seq, "', saw '", rec.s, "'");
        }
        advance(c);
    }
    if (!T_EOF(c) && !is_terminator(c->cp)) SAW(c, "expected value-terminator, saw '");
    sf_node *n = node_new(c, N_FLOAT);
    n->f = inf ? (negative ? -HUGE_VAL : HUGE_VAL) : NAN;
    c->scope = saved;
    return n;
}

static int digit_of(unsigned long v, int base)
{
    int d = is_digit(v) ? (int)(v - '0') : (is_hex(v) ? (int)((v | 0x20) - 'a' + 10) : 99);
    return d < base ? d : -1;
}

static sf_node *parse_integer(sf_ctx *c, int base)
{
    const char *saved = c->scope;
    c->scope = base == 10 ? "decimal integer"
                          : (base == 16 ? "hexadecimal integer" : (base == 8 ? "octal integer" : "binary integer"));
    int negative = 0;
    if (base == 10) {
        negative = c->cp == '-';
        if (c->cp == '+' || c->cp == '-') advance_more(c);
        if (!is_digit(c->cp)) SAW(c, "expected expected digit or sign, saw '");
    } else {
        const char *prefix = base == 16 ? "x" : (base == 8 ? "o" : "b");
        if (c->cp != '0') SAW(c, "expected '0', saw '");
        advance_more(c);
        if (c->cp != (unsigned char)prefix[0]) {
            char saw[8];
            cp_text(c, saw);
            SYNTAX(c, "expected '", prefix, "', saw '", saw, "'");
        }
        advance_more(c);
        if (digit_of(c->cp, base) < 0) SAW(c, "expected digit, saw '");
    }
    sf_buf digits = {0};
    int prev_us = -1; /* -1 nothing yet, 1 underscore, 0 digit */
    while (!T_EOF(c) && !is_terminator(c->cp)) {
        if (c->cp == '_') {
            if (prev_us != 0) SYNTAX(c, "underscores may only follow digits");
            prev_us = 1;
            advance_more(c);
            continue;
        }
        if (prev_us == 1 && digit_of(c->cp, base) < 0) SYNTAX(c, "underscores must be followed by digits");
        if (digit_of(c->cp, base) < 0) SAW(c, "expected digit, saw '");
        put_cp(c, &digits);
        prev_us = 0;
        advance(c);
    }
    if (prev_us == 1) {
        need_more(c);
        SYNTAX(c, "underscores must be followed by digits");
    }
    const char *full_prefix = base == 10 ? "" : (base == 16 ? "0x" : (base == 8 ? "0o" : "0b"));
    const char *msd = digits.s;
    size_t len = digits.len;
    if (len > 1 && base == 10 && msd[0] == '0') SYNTAX(c, "leading zeroes are prohibited");
    while (len > 1 && *msd == '0') ++msd, --len;
    size_t max_digits = base == 10 ? 19 : (base == 16 ? 16 : (base == 8 ? 21 : 63));
    unsigned long long limit = 9223372036854775807ull + (negative ? 1u : 0u), v = 0;
    int over = len > max_digits;
    for (size_t i = 0; i < len && !over; ++i) {
        unsigned long long d = (unsigned long long)digit_of((unsigned char)msd[i], base);
        if (v > (limit - d) / (unsigned long long)base)
            over = 1;
        else
            v = v * (unsigned long long)base + d;
    }
    if (over) SYNTAX(c, "'", full_prefix, digits.s, "' is not representable in 64 bits");
    sf_node *n = node_new(c, N_INTEGER);
    if (negative)
        n->i = v == 9223372036854775808ull ? (-9223372036854775807ll - 1) : -(long long)v;
    else
        n->i = (long long)v;
    c->scope = saved;
    return n;
}

static sf_node *parse_float(sf_ctx *c)
{
    const char *saved = c->scope;
    c->scope = "floating-point";
    int negative = c->cp == '-';
    if (c->cp == '+' || c->cp == '-') advance_more(c);
    sf_buf chars = {0};
    unsigned long prev = 0; /* 0: none */
    int seen_decimal = 0, seen_exponent = 0;
    char first_integer = 0;
    while (!T_EOF(c) && !is_terminator(c->cp)) {
        unsigned long v = c->cp;
        if (v == '_') {
            if (!prev || !is_digit(prev)) SYNTAX(c, "underscores may only follow digits");
            prev = v;
            advance_more(c);
            continue;
        }
        if (prev == '_' && !is_digit(v)) SYNTAX(c, "underscores must be followed by digits");
        if (v == '.') {
            if (!first_integer) SYNTAX(c, "expected decimal digit, saw '.'");
            if (seen_exponent) SYNTAX(c, "expected exponent decimal digit or sign, saw '.'");
            if (seen_decimal) SYNTAX(c, "expected decimal digit or exponent, saw '.'");
            seen_decimal = 1;
        } else if (v == 'e' || v == 'E') {
            if (prev && !is_digit(prev)) SAW(c, "expected decimal digit, saw '");
            if (seen_exponent) SAW(c, "expected decimal digit, saw '");
            seen_decimal = seen_exponent = 1;
        } else if (v == '+' || v == '-') {
            if (!seen_exponent) SAW(c, "expected decimal digit or '.', saw '");
            if (prev != 'e' && prev != 'E') SAW(c, "expected exponent digit, saw '");
        } else if (is_digit(v)) {
            if (!seen_decimal) {
                if (!first_integer)
                    first_integer = (char)v;
                else if (first_integer == '0')
                    SYNTAX(c, "leading zeroes are prohibited");
            }
        } else {
            SAW(c, "expected decimal digit, saw '");
        }
        put_cp(c, &chars);
        prev = v;
        advance(c);
    }
    if (prev == '_') {
        need_more(c);
        SYNTAX(c, "underscores must be followed by digits");
    }
    if (prev == 'e' || prev == 'E' || prev == '+' || prev == '-' || prev == '.') {
        need_more(c);
        SAW(c, "expected decimal digit, saw '");
    }
    if (!chars.s) buf_put(c, &chars, "", 0);
    /* toml++ converts with a stringstream: an overflow fails, an underflow gives 0 or a
     * subnormal */
    char *end;
    double d = strtod(chars.s, &end);
    if (end == chars.s || *end || isinf(d)) SYNTAX(c, "'", chars.s, "' could not be interpreted as a value");
    sf_node *n = node_new(c, N_FLOAT);
    n->f = negative ? -d : d;
    c->scope = saved;
    return n;
}

/* Dates and times (the scene format has none, but the type names the error). */
static int digit_run(sf_ctx *c, int n, unsigned *value)
{
    *value = 0;
    for (int i = 0; i < n; ++i) {
        need_more(c);
        if (!is_digit(c->cp)) return 0;
        *value = *value * 10 + (unsigned)(c->cp - '0');
        advance(c);
    }
    return 1;
}

/* "WHAT" followed by the number v. */
static _Noreturn void syntax_number(sf_ctx *c, const char *what, unsigned v)
{
    char b[16];
    snprintf(b, sizeof b, "%u", v);
    SYNTAX(c, what, b);
}

static void parse_date(sf_ctx *c, int part)
{
    const char *saved = c->scope;
    c->scope = "date";
    unsigned year, month, day;
    if (!digit_run(c, 4, &year)) SAW(c, "expected 4-digit year, saw '");
    int leap = year % 4 == 0 && (year % 100 != 0 || year % 400 == 0);
    need_more(c);
    if (c->cp != '-') SAW(c, "expected '-', saw '");
    advance_more(c);
    if (!digit_run(c, 2, &month)) SAW(c, "expected 2-digit month, saw '");
    if (month == 0 || month > 12) syntax_number(c, "expected month between 1 and 12 (inclusive), saw ", month);
    unsigned max_day =
        month == 2 ? (leap ? 29u : 28u) : (month == 4 || month == 6 || month == 9 || month == 11 ? 30u : 31u);
    need_more(c);
    if (c->cp != '-') SAW(c, "expected '-', saw '");
    advance_more(c);
    if (!digit_run(c, 2, &day)) SAW(c, "expected 2-digit day, saw '");
    if (day == 0 || day > max_day) {
        char b1[16], b2[16];
        snprintf(b1, sizeof b1, "%u", max_day);
        snprintf(b2, sizeof b2, "%u", day);
        SYNTAX(c, "expected day between 1 and ", b1, " (inclusive), saw ", b2);
    }
    if (!part && !T_EOF(c) && !is_terminator(c->cp)) SAW(c, "expected value-terminator, saw '");
    c->scope = saved;
}

static int offset_start(unsigned long v) { return v == '+' || v == '-' || v == 'Z' || v == 'z'; }

static void parse_time(sf_ctx *c, int part)
{
    const char *saved = c->scope;
    c->scope = "time";
    unsigned hour, minute, second;
    if (!digit_run(c, 2, &hour)) SAW(c, "expected 2-digit hour, saw '");
    if (hour > 23) syntax_number(c, "expected hour between 0 to 59 (inclusive), saw ", hour);
    need_more(c);
    if (c->cp != ':') SAW(c, "expected ':', saw '");
    advance_more(c);
    if (!digit_run(c, 2, &minute)) SAW(c, "expected 2-digit minute, saw '");
    if (minute > 59) syntax_number(c, "expected minute between 0 and 59 (inclusive), saw ", minute);
    need_more(c);
    if (c->cp != ':') SAW(c, "expected ':', saw '");
    advance_more(c);
    if (!digit_run(c, 2, &second)) SAW(c, "expected 2-digit second, saw '");
    if (second > 59) syntax_number(c, "expected second between 0 and 59 (inclusive), saw ", second);
    if (T_EOF(c) || is_terminator(c->cp) || (part && offset_start(c->cp))) {
        c->scope = saved;
        return;
    }
    if (c->cp != '.') SAW(c, "expected '.', saw '");
    advance_more(c);
    int n = 0;
    while (n < 64 && !T_EOF(c) && is_digit(c->cp)) {
        advance(c);
        ++n;
    }
    if (!n) {
        need_more(c);
        SAW(c, "expected fractional digits, saw '");
    } else if (!T_EOF(c)) {
        if (n == 64 && is_digit(c->cp)) SYNTAX(c, "fractional component exceeds maximum precision of 64");
        if (!part && !is_terminator(c->cp)) SAW(c, "expected value-terminator, saw '");
    }
    c->scope = saved;
}

static void parse_date_time(sf_ctx *c)
{
    const char *saved = c->scope;
    c->scope = "date-time";
    parse_date(c, 1);
    need_more(c);
    if (c->cp != ' ' && c->cp != 'T' && c->cp != 't') SAW(c, "expected space, 'T' or 't', saw '");
    advance_more(c);
    parse_time(c, 1);
    if (!T_EOF(c) && !is_terminator(c->cp)) {
        if (c->cp == 'Z' || c->cp == 'z') {
            advance(c);
        } else if (c->cp == '+' || c->cp == '-') {
            c->scope = "date-time offset";
            advance_more(c);
            unsigned hour, minute;
            if (!digit_run(c, 2, &hour)) SAW(c, "expected 2-digit hour, saw '");
            if (hour > 23) syntax_number(c, "expected hour between 0 and 23 (inclusive), saw ", hour);
            need_more(c);
            if (c->cp != ':') SAW(c, "expected ':', saw '");
            advance_more(c);
            if (!digit_run(c, 2, &minute)) SAW(c, "expected 2-digit minute, saw '");
            if (minute > 59) syntax_number(c, "expected minute between 0 and 59 (inclusive), saw ", minute);
            c->scope = "date-time";
        }
        if (!T_EOF(c) && !is_terminator(c->cp)) SAW(c, "expected value-terminator, saw '");
    }
    c->scope = saved;
}

/* A value that starts with a digit or a sign: toml++'s "traits" scan, simplified. */
enum {
    has_digits = 1,
    has_b = 2,
    has_e = 4,
    has_o = 8,
    has_p = 16,
    has_t = 32,
    has_x = 64,
    has_z = 128,
    has_colon = 256,
    has_plus = 512,
    has_minus = 1024,
    has_dot = 2048,
    begins_sign = 4096,
    begins_digit = 8192,
    begins_zero = 16384
};

typedef struct sf_scan {
    unsigned traits;
    char chars[128];
    size_t count, advances;
    int eof;
} sf_scan;

/* toml++'s scan(): up to a value terminator, collecting the value's "traits". */
static void scan_traits(sf_ctx *c, sf_scan *sc)
{
    if (T_EOF(c)) return;
    do {
        unsigned long v = c->cp;
        if (v != '_') {
            sc->chars[sc->count++] = (char)(v < 0x80 ? v : '?');
            unsigned *t = &sc->traits;
            if (is_digit(v)) {
                *t |= has_digits;
            } else if (is_alpha(v)) {
                switch (v | 0x20) {
                case 'b':
                    if (sc->count == 2 && (*t & begins_zero)) *t |= has_b;
                    break;
                case 'e':
                    if (sc->count > 1 && !(*t & (has_b | has_o | has_p | has_t | has_x | has_z | has_colon)) &&
                        (!(*t & (has_plus | has_minus)) || (*t & begins_sign)))
                        *t |= has_e;
                    break;
                case 'o':
                    if (sc->count == 2 && (*t & begins_zero)) *t |= has_o;
                    break;
                case 'p':
                    if (*t & has_x) *t |= has_p;
                    break;
                case 'x':
                    if ((sc->count == 2 && (*t & begins_zero)) ||
                        (sc->count == 3 && (*t & begins_sign) && sc->chars[1] == '0'))
                        *t |= has_x;
                    break;
                case 't': *t |= has_t; break;
                case 'z': *t |= has_z; break;
                }
            } else if (v == '+') {
                *t |= has_plus;
            } else if (v == '-') {
                *t |= has_minus;
            } else if (v == '.') {
                *t |= has_dot;
            } else if (v == ':') {
                *t |= has_colon;
            }
        }
        advance(c);
        ++sc->advances;
        sc->eof = T_EOF(c);
    } while (sc->advances < 127 && !T_EOF(c) && !is_terminator(c->cp));
}

/* A value that starts with a digit or a sign: toml++'s classification by traits. */
static sf_node *parse_number_like(sf_ctx *c, long line, long col)
{
    sf_scan sc;
    memset(&sc, 0, sizeof sc);
    if (is_digit(c->cp)) {
        sc.traits |= begins_digit;
        if (c->cp == '0') sc.traits |= begins_zero;
    } else if (c->cp == '+' || c->cp == '-') {
        sc.traits |= begins_sign;
    } else {
        syntax_at(c, line, col, "could not determine value type", END);
    }
    sf_mark start = mark(c);
    scan_traits(c, &sc);
    /* a date followed by a space: maybe a date-time with a space instead of the T */
    if (sc.count == 10 && (sc.traits | begins_zero) == (has_digits | begins_digit | begins_zero | has_minus) &&
        sc.chars[4] == '-' && sc.chars[7] == '-' && !T_EOF(c) && c->cp == ' ') {
        sf_scan pre = sc;
        sc.chars[sc.count++] = ' ';
        sc.traits |= has_t;
        advance(c);
        ++sc.advances;
        if (T_EOF(c) || !is_digit(c->cp)) {
            sc = pre;
        } else {
            sc.chars[sc.count++] = (char)c->cp;
            advance(c);
            ++sc.advances;
            scan_traits(c, &sc);
            if (sc.count == 12) sc = pre;
        }
    }
    const unsigned traits = sc.traits;
    const size_t count = sc.count;
    const char *chars = sc.chars;
    const int eof_scanning = sc.eof;
    reset(c, start);
    if (count == 1) {
        if (traits & begins_digit) {
            sf_node *n = node_new(c, N_INTEGER);
            n->i = (long long)(c->cp - '0');
            advance(c);
            return n;
        }
        SYNTAX(c, eof_scanning ? "encountered end-of-file" : "could not determine value type");
    }
    if (traits & has_p) {
        c->scope = "hexadecimal floating-point";
        SYNTAX(c, "hexadecimal floating-point values are not supported in TOML 1.0.0 and earlier");
    }
    if (traits & has_x) return parse_integer(c, 16);
    if (traits & has_o) return parse_integer(c, 8);
    if (traits & has_b) return parse_integer(c, 2);
    if ((traits & has_e) || ((traits & begins_digit) && chars[1] == '.')) return parse_float(c);
    if (traits & begins_sign) {
        if (count == 2 && (traits & has_digits)) {
            sf_node *n = node_new(c, N_INTEGER);
            int neg = c->cp == '-';
            advance(c);
            n->i = (long long)(c->cp - '0') * (neg ? -1 : 1);
            advance(c);
            return n;
        }
        if (is_digit((unsigned char)chars[1]) && count > 2 && chars[2] == '.') return parse_float(c);
        int ch = chars[1] | 0x20;
        if (ch == 'i' || ch == 'n') return parse_inf_or_nan(c);
    }
    const unsigned bzero = has_digits | begins_digit | begins_zero, bdigit = has_digits | begins_digit;
    const unsigned t = traits;
    const unsigned lead = t & (begins_digit | begins_zero | begins_sign | has_digits);
    if (t == bzero || t == bdigit || t == (begins_sign | has_digits | has_minus) ||
        t == (begins_sign | has_digits | has_plus))
        return parse_integer(c, 10);
    if ((lead == bzero || lead == bdigit) && t == (lead | has_dot)) return parse_float(c);
    if (t == (begins_sign | has_digits | has_dot | has_minus) || t == (begins_sign | has_digits | has_dot | has_plus))
        return parse_float(c);
    if ((lead == bzero || lead == bdigit) && (t == (lead | has_colon) || t == (lead | has_colon | has_dot))) {
        parse_time(c, 0);
        return node_new(c, N_TIME);
    }
    if (t == (bzero | has_minus) || t == (bdigit | has_minus)) {
        parse_date(c, 0);
        return node_new(c, N_DATE);
    }
    if (lead == bzero || lead == bdigit) {
        const unsigned rest = t & ~lead;
        static const unsigned forms[] = {
            has_minus | has_colon | has_t,           has_plus | has_minus | has_colon | has_t,
            has_minus | has_colon | has_dot | has_t, has_plus | has_minus | has_colon | has_dot | has_t,
            has_minus | has_colon | has_z | has_t,   has_minus | has_colon | has_dot | has_z | has_t};
        for (size_t i = 0; i < sizeof forms / sizeof forms[0]; ++i)
            if (rest == forms[i]) {
                parse_date_time(c);
                return node_new(c, N_DATE_TIME);
            }
    }
    syntax_at(c, line, col, "could not determine value type", END);
}

static sf_node *parse_value(sf_ctx *c)
{
    const char *saved = c->scope;
    c->scope = "value";
    if (++c->depth > 256) SYNTAX(c, "exceeded maximum nested value depth of 256 (TOML_MAX_NESTED_VALUES)");
    if (is_control(c->cp)) SYNTAX(c, "unexpected control character");
    if (c->cp == '_') SYNTAX(c, "values may not begin with underscores");
    long line = c->line, col = c->col;
    sf_node *v;
    switch (c->cp) {
    case '[': v = parse_array(c); break;
    case '{': v = parse_inline_table(c); break;
    case '.': v = parse_float(c); break;
    case '"':
    case '\'': {
        sf_buf s = {0};
        int multi;
        parse_string(c, &s, &multi);
        v = node_new(c, N_STRING);
        v->str = s.s;
        v->slen = s.len;
        break;
    }
    case 't':
    case 'f':
    case 'T':
    case 'F': v = parse_boolean(c); break;
    case 'i':
    case 'n':
    case 'I':
    case 'N': v = parse_inf_or_nan(c); break;
    default: v = parse_number_like(c, line, col);
    }
    --c->depth;
    c->scope = saved;
    return v;
}

static sf_node *table_array_add(sf_ctx *c, sf_node *a)
{
    sf_node *t = node_new(c, N_TABLE);
    a->items = sf_grow(c, a->items, &a->cap, a->n, sizeof *a->items);
    a->items[a->n++] = t;
    return t;
}

static sf_node *parse_table_header(sf_ctx *c, sf_node *root)
{
    const char *saved = c->scope;
    c->scope = "table header";
    long hline = c->line, hcol = c->col;
    int is_arr = 0;
    advance_more(c);
    int had_ws = consume_ws(c);
    need_more(c);
    if (c->cp == '[') {
        if (had_ws) SYNTAX(c, "[[array-of-table]] brackets must be contiguous (i.e. [ [ this ] ] is prohibited)");
        is_arr = 1;
        advance_more(c);
        consume_ws(c);
        need_more(c);
    }
    if (c->cp == ']') SYNTAX(c, "tables with blank bare keys are explicitly prohibited");
    sf_key k = {0};
    parse_key(c, &k);
    consume_ws(c);
    need_more(c);
    if (c->cp != ']') SAW(c, "expected ']', saw '");
    if (is_arr) {
        advance_more(c);
        if (c->cp != ']') SAW(c, "expected ']', saw '");
    }
    advance(c);
    consume_ws(c);
    if (!T_EOF(c) && !consume_comment(c) && !consume_line_break(c)) SAW(c, "expected a comment or whitespace, saw '");
    const char *as = is_arr ? "' as array-of-tables" : "' as table";
    sf_node *parent = root;
    for (size_t i = 0; i + 1 < k.n; ++i) {
        sf_entry *e = table_find(parent, k.seg[i].s, k.seg[i].len);
        if (e) {
            if (e->val->type == N_TABLE) {
                if (e->val->is_inline) SYNTAX(c, "cannot insert '", k.text.s, "' into existing inline table");
                parent = e->val;
            } else if (e->val->type == N_ARRAY && e->val->is_table_array) {
                parent = e->val->items[e->val->n - 1];
            } else {
                SYNTAX(c, "cannot redefine existing ", toml_type_name(e->val), " '", k.text.s, as);
            }
        } else {
            sf_node *p = node_new(c, N_TABLE);
            p->is_implicit = 1;
            table_add(c, parent, k.seg[i].s, k.seg[i].len, k.seg[i].line, k.seg[i].col, p);
            parent = p;
        }
    }
    const struct sf_seg *last = &k.seg[k.n - 1];
    sf_entry *e = table_find(parent, last->s, last->len);
    if (e) {
        sf_node *t = e->val;
        if (is_arr && t->type == N_ARRAY && t->is_table_array) {
            c->scope = saved;
            return table_array_add(c, t);
        }
        if (!is_arr && t->type == N_TABLE && t->is_implicit) {
            int ok = 1;
            for (size_t i = 0; i < t->nent; ++i) {
                const sf_node *v = t->ent[i].val;
                int tables = v->type == N_ARRAY && v->n > 0;
                for (size_t j = 0; tables && j < v->n; ++j) tables = v->items[j]->type == N_TABLE;
                if (v->type != N_TABLE && !tables) ok = 0;
            }
            if (ok) {
                t->is_implicit = 0;
                c->scope = saved;
                return t;
            }
        }
        if (!is_arr && t->type == N_TABLE)
            syntax_at(c, hline, hcol, "cannot redefine existing table '", k.text.s, "'", END);
        syntax_at(c, hline, hcol, "cannot redefine existing ", toml_type_name(t), " '", k.text.s, as, END);
    }
    sf_node *t;
    if (is_arr) {
        sf_node *a = node_new(c, N_ARRAY);
        a->is_table_array = 1;
        table_add(c, parent, last->s, last->len, last->line, last->col, a);
        t = table_array_add(c, a);
    } else {
        t = node_new(c, N_TABLE);
        table_add(c, parent, last->s, last->len, last->line, last->col, t);
    }
    c->scope = saved;
    return t;
}

static sf_node *parse_document(sf_ctx *c)
{
    sf_node *root = node_new(c, N_TABLE);
    sf_node *current = root;
    c->scope = "root table";
    c->line = c->col = 1;
    c->pline = c->pcol = 1;
    if (c->len >= 3 && c->src[0] == 0xef && c->src[1] == 0xbb && c->src[2] == 0xbf) c->pos = 3;
    utf8_scan(c, c->pos);
    if (!T_EOF(c)) load(c);
    while (!T_EOF(c)) {
        if (consume_ws(c) || consume_line_break(c) || consume_comment(c)) continue;
        if (c->cp == '[') {
            current = parse_table_header(c, root);
        } else if (is_bare(c->cp) || is_quote(c->cp)) {
            c->scope = "key-value pair";
            kvp(c, current);
            consume_ws(c);
            if (!T_EOF(c) && !consume_comment(c) && !consume_line_break(c))
                SAW(c, "expected a comment or whitespace, saw '");
            c->scope = "root table";
        } else {
            SAW(c, "expected keys, tables, whitespace or comments, saw '");
        }
    }
    return root;
}

/* ---------------------------------------------------------------------------------------------
 * 2. Exact expressions */

#if defined(__SIZEOF_INT128__)
__extension__ typedef __int128 sf_wide;
#define SF_RAT_MAX ((sf_wide)1 << 62)
#else
typedef long long sf_wide;
#define SF_RAT_MAX ((sf_wide)1 << 30)
#endif

/* See the top of the file. */
#define SF_EQUAL_TOLERANCE (64 * LDBL_EPSILON)
#define SF_PI 3.141592653589793238462643383279502884197L
#define SF_MAX_DECIMAL_EXPONENT 100000 /* as in the generator */
#define SF_MAX_NESTING 2000            /* deeper nesting is malformed here (GiNaC recurses) */

typedef struct rat {
    long long p, q; /* q > 0, gcd 1, |p|, q <= SF_RAT_MAX */
} rat;

/* A value: exactly a + b*Pi when exact, otherwise v (NaN: not real). d is the correctly rounded
 * double of a literal. */
typedef struct xv {
    int exact;
    rat a, b;
    long double v;
    int has_d;
    double d;
} xv;

static sf_wide w_abs(sf_wide x) { return x < 0 ? -x : x; }

static int rat_make(sf_wide p, sf_wide q, rat *r)
{
    if (q < 0) {
        p = -p;
        q = -q;
    }
    sf_wide a = w_abs(p), b = q;
    while (b) {
        sf_wide t = a % b;
        a = b;
        b = t;
    }
    if (a > 1) {
        p /= a;
        q /= a;
    }
    if (w_abs(p) > SF_RAT_MAX || q > SF_RAT_MAX) return 0;
    r->p = (long long)p;
    r->q = (long long)q;
    return 1;
}

static int rat_add(rat x, rat y, rat *r)
{
    return rat_make((sf_wide)x.p * y.q + (sf_wide)y.p * x.q, (sf_wide)x.q * y.q, r);
}
static int rat_mul(rat x, rat y, rat *r) { return rat_make((sf_wide)x.p * y.p, (sf_wide)x.q * y.q, r); }
static int rat_div(rat x, rat y, rat *r) { return rat_make((sf_wide)x.p * y.q, (sf_wide)x.q * y.p, r); }
static int rat_sign(rat x) { return (x.p > 0) - (x.p < 0); }
static int rat_is(rat x, long long p, long long q) { return x.p == p && x.q == q; }
static long double rat_ld(rat x) { return (long double)x.p / (long double)x.q; }

static const rat R0 = {0, 1}, R1 = {1, 1};

static xv xv_real(long double v)
{
    xv x;
    memset(&x, 0, sizeof x);
    x.v = v;
    return x;
}

static xv xv_exact(rat a, rat b)
{
    xv x;
    memset(&x, 0, sizeof x);
    x.exact = 1;
    x.a = a;
    x.b = b;
    x.v = rat_ld(a) + (b.p ? (long double)b.p * SF_PI / (long double)b.q : 0.0L);
    return x;
}

static xv xv_rat(long long p, long long q)
{
    rat r = {p, q};
    return xv_exact(r, R0);
}

static int xv_zero(const xv *x) { return x->exact && x->a.p == 0 && x->b.p == 0; }
static int xv_is_rat(const xv *x) { return x->exact && x->b.p == 0; }
static int xv_is_pi(const xv *x) { return x->exact && x->a.p == 0 && x->b.p != 0; }

static xv xv_neg(xv x)
{
    if (x.exact) {
        x.a.p = -x.a.p;
        x.b.p = -x.b.p;
    }
    x.v = -x.v;
    x.d = -x.d;
    return x;
}

static xv xv_add(xv x, xv y)
{
    if (xv_zero(&x)) return y;
    if (xv_zero(&y)) return x;
    rat a, b;
    if (x.exact && y.exact && rat_add(x.a, y.a, &a) && rat_add(x.b, y.b, &b)) return xv_exact(a, b);
    return xv_real(x.v + y.v);
}

static xv xv_mul(xv x, xv y)
{
    if (xv_zero(&x) || xv_zero(&y)) return xv_rat(0, 1);
    if (x.exact && y.exact) {
        if (!xv_is_rat(&x)) {
            xv t = x;
            x = y;
            y = t;
        }
        rat a, b;
        if (xv_is_rat(&x) && rat_mul(x.a, y.a, &a) && rat_mul(x.a, y.b, &b)) return xv_exact(a, b);
    }
    return xv_real(x.v * y.v);
}

/* x / y, y not zero. */
static xv xv_div(xv x, xv y)
{
    if (xv_zero(&x)) return xv_rat(0, 1);
    if (x.exact && y.exact) {
        rat a, b;
        if (xv_is_rat(&y) && rat_div(x.a, y.a, &a) && rat_div(x.b, y.a, &b)) return xv_exact(a, b);
        if (xv_is_pi(&y) && x.a.p == 0 && rat_div(x.b, y.b, &b)) return xv_exact(b, R0);
    }
    return xv_real(x.v / y.v);
}

/* The integer r with r^k = n (n >= 0), or -1. */
static long long iroot(long long n, long long k)
{
    if (n < 2) return n;
    if (k >= 63) return -1;
    long long r = (long long)floorl(powl((long double)n, 1.0L / (long double)k) + 0.5L);
    for (long long cand = r > 1 ? r - 1 : 1; cand <= r + 1; ++cand) {
        sf_wide p = 1;
        int over = 0;
        for (long long i = 0; i < k && !over; ++i) {
            p *= cand;
            if (p > n) over = 1;
        }
        if (!over && p == n) return cand;
    }
    return -1;
}

/* x^n exactly for a rational x and an integer n, or 0 (overflow). */
static int rat_pow(rat x, long long n, rat *r)
{
    rat acc = R1, base = x;
    if (n < 0) {
        if (!rat_div(R1, x, &base)) return 0;
        n = -n;
    }
    if (base.p == 1 && base.q == 1) {
        *r = R1;
        return 1;
    }
    if (base.p == -1 && base.q == 1) {
        r->p = n % 2 ? -1 : 1;
        r->q = 1;
        return 1;
    }
    for (long long i = 0; i < n; ++i)
        if (!rat_mul(acc, base, &acc)) return 0;
    *r = acc;
    return 1;
}

/* The evaluation: tokens, then GiNaC's grammar. */
enum { K_END, K_NUM, K_FUN, K_PI, K_OP };
enum { F_SIN, F_COS, F_TAN, F_ASIN, F_ACOS, F_ATAN, F_SQRT, F_EXP, F_LOG };

typedef struct tok {
    int kind, op; /* K_OP: the character; K_FUN: F_* */
    xv val;
} tok;

typedef struct ev {
    sf_ctx *c;
    const char *key, *text;
    size_t len;
    tok *t;
    size_t i, n;
    int nesting;
} ev;

static _Noreturn void ev_malformed(ev *e)
{
    m_key(e->c, e->key);
    m_str(e->c, "malformed number or expression ");
    m_quote(e->c, e->text, e->len);
    sf_exit(e->c, SOK3_EINVAL);
}

static _Noreturn void ev_cannot(ev *e, const char *why)
{
    m_key(e->c, e->key);
    m_str(e->c, "cannot evaluate ");
    m_quote(e->c, e->text, e->len);
    m_str(e->c, ": ");
    m_str(e->c, why);
    sf_exit(e->c, SOK3_EDOMAIN);
}

/* A decimal: digits (whole and fraction, no point) times 10^exponent. */
static xv decimal_value(sf_ctx *c, const char *digits, size_t nd, long exponent)
{
    while (nd && *digits == '0') ++digits, --nd;
    while (nd && digits[nd - 1] == '0') --nd, ++exponent;
    if (nd == 0) return xv_rat(0, 1);
    sf_buf s = {0};
    buf_put(c, &s, digits, nd);
    char e[32];
    snprintf(e, sizeof e, "e%ld", exponent);
    buf_put(c, &s, e, strlen(e));
    xv x = xv_real(strtold(s.s, NULL));
    x.has_d = 1;
    x.d = strtod(s.s, NULL);
    if (nd <= 18 && exponent >= -18 && exponent <= 36) {
        sf_wide m = 0, den = 1;
        for (size_t i = 0; i < nd; ++i) m = m * 10 + (digits[i] - '0');
        int ok = 1;
        for (long k = 0; k < exponent && ok; ++k) {
            if (m > SF_RAT_MAX) ok = 0;
            m *= 10;
        }
        for (long k = 0; k < -exponent; ++k) den *= 10;
        rat r;
        if (ok && rat_make(m, den, &r)) {
            xv y = xv_exact(r, R0);
            y.has_d = 1;
            y.d = x.d;
            return y;
        }
    }
    return x;
}

/* The generator's rewrite_decimals(), producing tokens: characters outside the expression
 * alphabet and identifiers other than the allowed ones are malformed, a decimal exponent above
 * 100000 cannot be evaluated; the first problem from the left wins. */
static void tokenize(ev *e)
{
    static const char *const funs[] = {"sin", "cos", "tan", "asin", "acos", "atan", "sqrt", "exp", "log"};
    const char *s = e->text;
    size_t n = e->len, i = 0, cap = 0;
    e->n = 0;
    e->t = NULL;
    while (i < n) {
        unsigned char ch = (unsigned char)s[i];
        tok t;
        memset(&t, 0, sizeof t);
        if (ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r') {
            ++i;
            continue;
        } else if (is_alpha(ch) || ch == '_') {
            size_t j = i;
            while (j < n && (is_alpha((unsigned char)s[j]) || is_digit((unsigned char)s[j]) || s[j] == '_')) ++j;
            size_t len = j - i;
            t.kind = -1;
            if (len == 2 && memcmp(s + i, "Pi", 2) == 0) t.kind = K_PI;
            for (int f = 0; f < 9; ++f)
                if (strlen(funs[f]) == len && memcmp(s + i, funs[f], len) == 0) t.kind = K_FUN, t.op = f;
            if (t.kind < 0) ev_malformed(e);
            i = j;
        } else if (is_digit(ch) || (ch == '.' && i + 1 < n && is_digit((unsigned char)s[i + 1]))) {
            sf_buf digits = {0};
            buf_put(e->c, &digits, "", 0);
            size_t nfrac = 0;
            while (i < n && is_digit((unsigned char)s[i])) buf_put(e->c, &digits, s + i++, 1);
            if (i < n && s[i] == '.') {
                ++i;
                while (i < n && is_digit((unsigned char)s[i])) buf_put(e->c, &digits, s + i++, 1), ++nfrac;
            }
            long exponent = 0;
            if (i < n && (s[i] == 'e' || s[i] == 'E')) {
                size_t j = i + 1;
                int negative = 0;
                if (j < n && (s[j] == '+' || s[j] == '-')) negative = s[j++] == '-';
                if (j < n && is_digit((unsigned char)s[j])) {
                    int too_big = 0;
                    while (j < n && is_digit((unsigned char)s[j])) {
                        if (!too_big) {
                            exponent = exponent * 10 + (s[j] - '0');
                            too_big = exponent > SF_MAX_DECIMAL_EXPONENT;
                        }
                        ++j;
                    }
                    if (too_big) ev_cannot(e, "decimal exponent out of range");
                    if (negative) exponent = -exponent;
                    i = j;
                }
            }
            t.kind = K_NUM;
            t.val = decimal_value(e->c, digits.s, digits.len, exponent - (long)nfrac);
        } else if (ch != '\0' && strchr("+-*/^()", ch)) {
            t.kind = K_OP;
            t.op = ch;
            ++i;
        } else {
            ev_malformed(e);
        }
        e->t = sf_grow(e->c, e->t, &cap, e->n, sizeof *e->t);
        e->t[e->n++] = t;
    }
    e->t = sf_grow(e->c, e->t, &cap, e->n, sizeof *e->t);
    memset(&e->t[e->n], 0, sizeof *e->t);
    e->t[e->n].kind = K_END;
}

static const tok *cur(const ev *e) { return &e->t[e->i]; }
static int cur_op(const ev *e) { return cur(e)->kind == K_OP ? cur(e)->op : 0; }
static int is_binop(int op) { return op == '+' || op == '-' || op == '*' || op == '/' || op == '^'; }
static int tok_prec(int op)
{
    return op == '+' || op == '-' ? 20 : (op == '*' || op == '/' ? 40 : (op == '^' ? 60 : -1));
}

/* GiNaC's power::eval() and numeric powers, for the cases that stay exact. */
static xv xv_pow(ev *e, xv x, xv y)
{
    if (xv_is_rat(&y)) {
        if (y.a.p == 0) {
            if (xv_zero(&x)) ev_cannot(e, "pow(0,0) is undefined");
            return xv_rat(1, 1);
        }
        if (xv_zero(&x)) {
            if (y.a.p < 0) ev_cannot(e, "division by zero");
            return xv_rat(0, 1);
        }
        if (rat_is(y.a, 1, 1)) return x;
        if (xv_is_rat(&x)) {
            rat r;
            if (y.a.q == 1) {
                if (rat_pow(x.a, y.a.p, &r)) return xv_exact(r, R0);
            } else if (x.a.p < 0) {
                return xv_real(NAN); /* a principal root of a negative number: not real */
            } else {
                long long num = iroot(x.a.p, y.a.q), den = iroot(x.a.q, y.a.q);
                rat root = {num, den};
                if (num >= 0 && den > 0 && rat_pow(root, y.a.p, &r)) return xv_exact(r, R0);
            }
        }
    } else if (xv_is_rat(&x) && rat_is(x.a, 1, 1)) {
        return xv_rat(1, 1);
    }
    return xv_real(powl(x.v, y.v));
}

/* r mod m for a rational r and m = 1 or 2: in [0, m). */
static rat rat_mod(rat r, long long m)
{
    sf_wide period = (sf_wide)m * r.q;
    sf_wide k = r.p / period;
    if ((sf_wide)r.p - k * period < 0) --k;
    rat out = R0;
    rat_make((sf_wide)r.p - k * period, r.q, &out);
    return out;
}

/* sin(b Pi) for a rational b, exactly where GiNaC gives a rational. */
static int sin_pi(rat b, rat *out)
{
    rat r = rat_mod(b, 2);
    static const long long table[][4] = {{0, 1, 0, 1}, {1, 1, 0, 1}, {1, 2, 1, 1},  {3, 2, -1, 1},
                                         {1, 6, 1, 2}, {5, 6, 1, 2}, {7, 6, -1, 2}, {11, 6, -1, 2}};
    for (size_t i = 0; i < sizeof table / sizeof table[0]; ++i)
        if (rat_is(r, table[i][0], table[i][1])) {
            out->p = table[i][2];
            out->q = table[i][3];
            return 1;
        }
    return 0;
}

static xv apply(ev *e, int f, xv x)
{
    rat r;
    const rat half = {1, 2};
    switch (f) {
    case F_SIN:
        if (xv_zero(&x)) return x;
        if (xv_is_pi(&x) && sin_pi(x.b, &r)) return xv_exact(r, R0);
        return xv_real(sinl(x.v));
    case F_COS:
        if (xv_zero(&x)) return xv_rat(1, 1);
        if (xv_is_pi(&x) && rat_add(x.b, half, &r) && sin_pi(r, &r)) return xv_exact(r, R0);
        return xv_real(cosl(x.v));
    case F_TAN:
        if (xv_zero(&x)) return x;
        if (xv_is_pi(&x)) {
            rat m = rat_mod(x.b, 1);
            if (rat_is(m, 0, 1)) return xv_rat(0, 1);
            if (rat_is(m, 1, 2)) ev_cannot(e, "simple pole");
            if (rat_is(m, 1, 4)) return xv_rat(1, 1);
            if (rat_is(m, 3, 4)) return xv_rat(-1, 1);
        }
        return xv_real(tanl(x.v));
    case F_ASIN:
    case F_ACOS:
        if (xv_is_rat(&x)) {
            /* asin and acos of 0, +-1/2, +-1 are rational multiples of Pi */
            static const long long as[][4] = {{0, 1, 0, 1}, {1, 1, 1, 2}, {-1, 1, -1, 2}, {1, 2, 1, 6}, {-1, 2, -1, 6}};
            for (size_t i = 0; i < sizeof as / sizeof as[0]; ++i)
                if (rat_is(x.a, as[i][0], as[i][1])) {
                    rat b = {as[i][2], as[i][3]};
                    if (f == F_ACOS) rat_add(half, (rat){-b.p, b.q}, &b); /* acos = Pi/2 - asin */
                    return b.p ? xv_exact(R0, b) : xv_rat(0, 1);
                }
            if (x.a.p > x.a.q || -x.a.p > x.a.q) return xv_real(NAN);
        }
        return xv_real(f == F_ASIN ? asinl(x.v) : acosl(x.v));
    case F_ATAN:
        if (xv_zero(&x)) return x;
        if (xv_is_rat(&x) && rat_is(x.a, 1, 1)) return xv_exact(R0, (rat){1, 4});
        if (xv_is_rat(&x) && rat_is(x.a, -1, 1)) return xv_exact(R0, (rat){-1, 4});
        return xv_real(atanl(x.v));
    case F_SQRT: return xv_pow(e, x, xv_exact(half, R0));
    case F_EXP:
        if (xv_zero(&x)) return xv_rat(1, 1);
        return xv_real(expl(x.v));
    default: /* F_LOG */
        if (xv_is_rat(&x)) {
            if (x.a.p == 0) ev_cannot(e, "log(0)");
            if (rat_is(x.a, 1, 1)) return xv_rat(0, 1);
            if (x.a.p < 0) return xv_real(NAN); /* log of a negative number: not real */
        }
        return xv_real(logl(x.v));
    }
}

static xv sum(const xv *a, size_t n)
{
    xv s = a[0];
    for (size_t i = 1; i < n; ++i) s = xv_add(s, a[i]);
    return s;
}

static xv product(const xv *a, size_t n)
{
    xv p = a[0];
    for (size_t i = 1; i < n; ++i) p = xv_mul(p, a[i]);
    return p;
}

/* GiNaC's make_binop_expr(). */
static xv make_binop(ev *e, int op, const xv *args, size_t n)
{
    switch (op) {
    case '+': return sum(args, n);
    case '-': return xv_add(args[0], xv_neg(sum(args + 1, n - 1)));
    case '*': return product(args, n);
    case '/': {
        xv den = product(args + 1, n - 1);
        if (xv_zero(&den)) ev_cannot(e, "division by zero");
        return xv_div(args[0], den);
    }
    default: /* '^': GiNaC has no chained powers */
        if (n != 2) ev_malformed(e);
        return xv_pow(e, args[0], args[1]);
    }
}

static xv parse_expression(ev *e);

static xv parse_binop_rhs(ev *e, int expr_prec, xv lhs);

static xv parse_primary(ev *e)
{
    const tok *t = cur(e);
    if (++e->nesting > SF_MAX_NESTING) ev_malformed(e);
    xv v;
    switch (t->kind) {
    case K_FUN: {
        int f = t->op;
        ++e->i;
        if (cur_op(e) != '(') ev_malformed(e); /* an unknown symbol */
        ++e->i;
        if (cur_op(e) == ')') ev_malformed(e); /* no function with 0 arguments */
        xv arg = parse_expression(e);
        if (cur_op(e) != ')') ev_malformed(e);
        ++e->i;
        v = apply(e, f, arg);
        break;
    }
    case K_PI:
        ++e->i;
        v = xv_exact(R0, R1);
        break;
    case K_NUM:
        v = t->val;
        ++e->i;
        break;
    case K_OP:
        if (t->op == '(') {
            ++e->i;
            v = parse_expression(e);
            if (cur_op(e) != ')') ev_malformed(e);
            ++e->i;
            break;
        }
        if (t->op == '-' || t->op == '+') { /* GiNaC: 0 followed by the rest, "-a+b" = 0 - a + b */
            v = parse_binop_rhs(e, 0, xv_rat(0, 1));
            break;
        }
        ev_malformed(e);
    default: ev_malformed(e);
    }
    --e->nesting;
    return v;
}

static xv parse_expression(ev *e)
{
    xv lhs = parse_primary(e);
    return parse_binop_rhs(e, 0, lhs);
}

/* GiNaC's parse_binop_rhs(), operands collected and combined as there. */
static xv parse_binop_rhs(ev *e, int expr_prec, xv lhs)
{
    size_t n = 1, cap = 4;
    xv *args = sf_alloc(e->c, cap * sizeof *args);
    args[0] = lhs;
    int binop = -1, orig = -1, flip = 0;
    for (;;) {
        int op = cur_op(e);
        if (!is_binop(op)) return n > 1 ? make_binop(e, orig, args, n) : lhs;
        if (n == 1) orig = op;
        binop = op;
        int prec = tok_prec(op);
        if (prec < expr_prec) return n > 1 ? make_binop(e, orig, args, n) : lhs;
        ++e->i;
        xv rhs = parse_primary(e);
        if (prec < tok_prec(cur_op(e))) rhs = parse_binop_rhs(e, prec + 1, rhs);
        if (flip) rhs = xv_neg(rhs);
        args = sf_grow(e->c, args, &cap, n, sizeof *args);
        args[n++] = rhs;
        int next = cur_op(e);
        if (binop == next) continue;
        if ((binop == '+' && next == '-') || (binop == '-' && next == '+')) {
            flip = next != orig;
            continue;
        }
        lhs = make_binop(e, orig, args, n);
        n = 1;
        args[0] = lhs;
    }
}

/* A value with its text, for messages. */
typedef struct sval {
    xv x;
    const char *text;
    size_t len;
} sval;

/* The generator's parse_exact(): `where` is "KEY". */
static sval parse_exact(sf_ctx *c, const char *text, size_t len, const char *key)
{
    ev e;
    memset(&e, 0, sizeof e);
    e.c = c;
    e.key = key;
    e.text = text;
    e.len = len;
    tokenize(&e);
    xv v = parse_expression(&e);
    if (cur(&e)->kind != K_END) ev_malformed(&e);
    if (isnan(v.v)) {
        m_key(c, key);
        m_str(c, "must be a real number, got ");
        m_quote(c, text, len);
        sf_exit(c, SOK3_EDOMAIN);
    }
    if (fabsl(v.v) > (long double)DBL_MAX)
        fail(c, SOK3_ENONFINITE, key, "must be finite, got ", v.v < 0 ? "-inf" : "inf", END);
    sval s = {v, text, len};
    return s;
}

/* sign(a - b): exact for exact values, else with the tolerance (see the top of the file). */
static int compare(xv a, xv b)
{
    if (a.exact && b.exact) {
        rat da, db;
        if (rat_add(a.a, (rat){-b.a.p, b.a.q}, &da) && rat_add(a.b, (rat){-b.b.p, b.b.q}, &db)) {
            if (db.p == 0) return rat_sign(da);
            long double d = rat_ld(da) + (long double)db.p * SF_PI / (long double)db.q;
            return (d > 0) - (d < 0);
        }
    }
    long double d = a.v - b.v;
    long double scale = fabsl(a.v) > fabsl(b.v) ? fabsl(a.v) : fabsl(b.v);
    if (scale < 1) scale = 1;
    if (fabsl(d) < SF_EQUAL_TOLERANCE * scale) return 0;
    return (d > 0) - (d < 0);
}

/* GiNaC's printing of exact values; other values as typed, without blanks. */
static void m_value(sf_ctx *c, const sval *s)
{
    char b[64];
    const xv *x = &s->x;
    if (xv_is_rat(x)) {
        if (x->a.q == 1)
            snprintf(b, sizeof b, "%lld", x->a.p);
        else
            snprintf(b, sizeof b, "%lld/%lld", x->a.p, x->a.q);
        m_str(c, b);
    } else if (xv_is_pi(x)) {
        if (rat_is(x->b, 1, 1))
            m_str(c, "Pi");
        else if (rat_is(x->b, -1, 1))
            m_str(c, "-Pi");
        else if (x->b.q == 1)
            snprintf(b, sizeof b, "%lld*Pi", x->b.p), m_str(c, b);
        else
            snprintf(b, sizeof b, "%lld/%lld*Pi", x->b.p, x->b.q), m_str(c, b);
    } else {
        for (size_t i = 0; i < s->len; ++i)
            if (!strchr(" \t\n\r", s->text[i])) m_put(c, &s->text[i], 1);
    }
}

static double to_double(const xv *x)
{
    const long long two53 = 9007199254740992ll;
    if (xv_is_rat(x) && x->a.p <= two53 && -x->a.p <= two53 && x->a.q <= two53) return (double)x->a.p / (double)x->a.q;
    if (x->has_d) return x->d;
    return (double)x->v;
}

/* ---------------------------------------------------------------------------------------------
 * 3. The scene */

static const char *const dynamics_names[] = {"lewis_simo", "munthe_kaas", NULL};
static const unsigned dynamics_bits[] = {SOK3_METHOD_LEWIS_SIMO, SOK3_METHOD_MUNTHE_KAAS};
static const char *const attitude_names[] = {"mrp_heun",   "akw_cayley",   "akw_exp", "buss", "hairer",
                                             "buss_paper", "hairer_paper", "rk4",     NULL};
static const unsigned attitude_bits[] = {SOK3_METHOD_MRP_HEUN,     SOK3_METHOD_AKW_CAYLEY, SOK3_METHOD_AKW_EXP,
                                         SOK3_METHOD_BUSS,         SOK3_METHOD_HAIRER,     SOK3_METHOD_BUSS_PAPER,
                                         SOK3_METHOD_HAIRER_PAPER, SOK3_METHOD_RK4};
static const char *const precision_names[] = {"double", "long_double", "float128", NULL};
static const unsigned precision_bits[] = {SOK3_SCENE_DOUBLE, SOK3_SCENE_LONG_DOUBLE, SOK3_SCENE_FLOAT128};

/* The generator's shortest_decimal(). */
static void shortest_decimal(double d, char buf[64])
{
    for (int p = 1; p <= 17; ++p) {
        snprintf(buf, 64, "%.*g", p, d);
        if (strtod(buf, NULL) == d) break;
    }
}

/* The generator's reader::value(). */
static sval value(sf_ctx *c, const sf_node *n, const char *key)
{
    char buf[64];
    switch (n->type) {
    case N_STRING: return parse_exact(c, n->str, n->slen, key);
    case N_INTEGER: {
        snprintf(buf, sizeof buf, "%lld", n->i);
        char *t = sf_alloc(c, strlen(buf) + 1);
        strcpy(t, buf);
        return parse_exact(c, t, strlen(t), key);
    }
    case N_FLOAT: {
        if (isnan(n->f)) fail(c, SOK3_ENONFINITE, key, "must be finite, got nan", END);
        if (isinf(n->f))
            fail(c, SOK3_ENONFINITE, key, n->f < 0 ? "must be finite, got -inf" : "must be finite, got inf", END);
        shortest_decimal(n->f, buf);
        char *t = sf_alloc(c, strlen(buf) + 1);
        strcpy(t, buf);
        return parse_exact(c, t, strlen(t), key);
    }
    default: fail(c, SOK3_EINVAL, key, "expected a number or a string, got ", gen_type_name(n), END);
    }
}

static void values(sf_ctx *c, const sf_node *n, const char *key, sval *out, size_t count)
{
    char nb[32];
    snprintf(nb, sizeof nb, "%zu", count);
    if (n->type != N_ARRAY)
        fail(c, SOK3_EINVAL, key, "expected an array of ", nb, " values, got ", gen_type_name(n), END);
    if (n->n != count) {
        char got[32];
        snprintf(got, sizeof got, "%zu", n->n);
        fail(c, SOK3_EINVAL, key, "expected an array of ", nb, " values, got ", got, END);
    }
    for (size_t i = 0; i < count; ++i) {
        char item[128];
        snprintf(item, sizeof item, "%s[%zu]", key, i);
        out[i] = value(c, n->items[i], item);
    }
}

static const sf_node *section(sf_ctx *c, const sf_node *root, const char *name)
{
    const sf_node *n = table_get(root, name);
    if (!n) return NULL;
    if (n->type != N_TABLE) fail(c, SOK3_EINVAL, name, "expected a table, got ", gen_type_name(n), END);
    return n;
}

static const sf_node *required(sf_ctx *c, const sf_node *t, const char *sec, const char *key)
{
    const sf_node *n = table_get(t, key);
    if (!n) {
        char k[64];
        snprintf(k, sizeof k, "%s.%s", sec, key);
        fail(c, SOK3_EINVAL, k, "missing required key", END);
    }
    return n;
}

/* The generator's reader::methods(); returns the bits, *first the bit of the first entry. */
static unsigned methods(sf_ctx *c, const sf_node *run, const char *name, const char *const *known, const unsigned *bits,
                        unsigned fallback, unsigned *first)
{
    char key[64];
    snprintf(key, sizeof key, "run.%s", name);
    const sf_node *n = table_get(run, name);
    if (first) *first = fallback;
    if (!n) return fallback;
    if (n->type != N_ARRAY) fail(c, SOK3_EINVAL, key, "expected an array of strings", END);
    for (size_t i = 0; i < n->n; ++i)
        if (n->items[i]->type != N_STRING) fail(c, SOK3_EINVAL, key, "expected an array of strings", END);
    unsigned got = 0;
    if (first) *first = 0;
    for (size_t i = 0; i < n->n; ++i) {
        const sf_node *m = n->items[i];
        char item[128];
        snprintf(item, sizeof item, "%s[%zu]", key, i);
        int k = -1;
        for (int j = 0; known[j]; ++j)
            if (strlen(known[j]) == m->slen && memcmp(known[j], m->str, m->slen) == 0) k = j;
        if (k < 0) {
            m_key(c, item);
            m_str(c, "unknown method ");
            m_quote(c, m->str, m->slen);
            m_str(c, ", expected one of: ");
            for (int j = 0; known[j]; ++j) {
                if (j) m_str(c, ", ");
                m_str(c, known[j]);
            }
            sf_exit(c, SOK3_EINVAL);
        }
        if (got & bits[k]) {
            m_key(c, item);
            m_str(c, "duplicate method ");
            m_quote(c, m->str, m->slen);
            sf_exit(c, SOK3_EINVAL);
        }
        if (first && !got) *first = bits[k];
        got |= bits[k];
    }
    return got;
}

/* The generator's reject_unknown_keys(): the first unknown key in document order. */
static void reject_unknown_keys(sf_ctx *c, const sf_node *root)
{
    static const char *const sections[][7] = {{"body", "inertia", NULL},
                                              {"control", "gains", NULL},
                                              {"initial", "pi", "attitude", NULL},
                                              {"run", "dt", "t_end", "dynamics", "attitude", "precision", NULL}};
    const sf_entry *best = NULL;
    const char *best_section = NULL;
    for (size_t i = 0; i < root->nent; ++i) {
        const sf_entry *e = &root->ent[i];
        int known = -1, plain = 0;
        if ((e->klen == 4 && memcmp(e->key, "name", 4) == 0) ||
            (e->klen == 11 && memcmp(e->key, "description", 11) == 0))
            plain = 1;
        for (int s = 0; s < 4; ++s)
            if (strlen(sections[s][0]) == e->klen && memcmp(sections[s][0], e->key, e->klen) == 0) known = s;
        if (!plain && known < 0) {
            if (!best || e->line < best->line || (e->line == best->line && e->col < best->col)) {
                best = e;
                best_section = NULL;
            }
            continue;
        }
        if (plain || e->val->type != N_TABLE) continue;
        const sf_node *t = e->val;
        for (size_t j = 0; j < t->nent; ++j) {
            const sf_entry *k = &t->ent[j];
            int ok = 0;
            for (int m = 1; sections[known][m]; ++m)
                if (strlen(sections[known][m]) == k->klen && memcmp(sections[known][m], k->key, k->klen) == 0) ok = 1;
            if (!ok && (!best || k->line < best->line || (k->line == best->line && k->col < best->col))) {
                best = k;
                best_section = sections[known][0];
            }
        }
    }
    if (!best) return;
    c->msg_len = 0;
    m_str(c, c->path);
    m_str(c, ": ");
    if (best_section) {
        m_str(c, best_section);
        m_str(c, ".");
    }
    m_put(c, best->key, best->klen);
    m_str(c, ": unknown key");
    sf_exit(c, SOK3_EINVAL);
}

static int is_c_identifier(const char *s, size_t n)
{
    if (n == 0) return 0;
    if (!is_alpha((unsigned char)s[0]) && s[0] != '_') return 0;
    for (size_t i = 0; i < n; ++i)
        if (!is_alpha((unsigned char)s[i]) && !is_digit((unsigned char)s[i]) && s[i] != '_') return 0;
    return 1;
}

static void read_file(sf_ctx *c)
{
    errno = 0;
    FILE *f = fopen(c->path, "rb");
    if (!f) {
        const char *why = strerror(errno);
        c->msg_len = 0;
        m_str(c, c->path);
        m_str(c, ": cannot read scene file: ");
        m_str(c, why);
        sf_exit(c, SOK3_EINVAL);
    }
    size_t cap = 8192, len = 0;
    unsigned char *buf = malloc(cap);
    for (;;) {
        if (!buf) break;
        if (len == cap) {
            unsigned char *nb = cap < ((size_t)-1) / 2 ? realloc(buf, cap * 2) : NULL;
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0) break;
    }
    int err = ferror(f) ? errno : 0;
    fclose(f);
    if (!buf || err) {
        const char *why = buf ? strerror(err) : "out of memory";
        free(buf);
        c->msg_len = 0;
        m_str(c, c->path);
        m_str(c, ": cannot read scene file: ");
        m_str(c, why);
        sf_exit(c, SOK3_EINVAL);
    }
    c->file = buf;
    c->src = buf;
    c->len = len;
}

static int read_scene(sf_ctx *c, sok3_scene_file *s)
{
    if (setjmp(c->jump)) return c->status;
    read_file(c);
    const sf_node *root = parse_document(c);
    reject_unknown_keys(c, root);

    /* name, description */
    {
        const sf_node *n = table_get(root, "name");
        if (!n) fail(c, SOK3_EINVAL, "name", "missing required key", END);
        if (n->type != N_STRING) fail(c, SOK3_EINVAL, "name", "expected a string", END);
        if (!is_c_identifier(n->str, n->slen)) {
            m_key(c, "name");
            m_quote(c, n->str, n->slen);
            m_str(c, " is not a C identifier");
            sf_exit(c, SOK3_EINVAL);
        }
        if (n->slen == 10 && memcmp(n->str, "parametric", 10) == 0)
            fail(c, SOK3_EINVAL, "name", "\"parametric\" is reserved for the parametric model", END);
        if (n->slen >= sizeof s->name) {
            char lim[80];
            snprintf(lim, sizeof lim, "longer than %zu characters (the limit of the sok3 runtime)", sizeof s->name - 1);
            fail(c, SOK3_EINVAL, "name", lim, END);
        }
        memcpy(s->name, n->str, n->slen);
        s->name[n->slen] = '\0';
        const sf_node *d = table_get(root, "description");
        if (d) {
            if (d->type != N_STRING) fail(c, SOK3_EINVAL, "description", "expected a string", END);
            size_t len = strlen(d->str); /* up to an embedded NUL */
            if (len >= sizeof s->description) {
                len = sizeof s->description - 1;
                while (len > 0 && ((unsigned char)d->str[len] & 0xc0) == 0x80) --len;
            }
            memcpy(s->description, d->str, len);
            s->description[len] = '\0';
        }
    }

    /* body */
    {
        const sf_node *body = section(c, root, "body");
        sval I[3];
        values(c, required(c, body, "body", "inertia"), "body.inertia", I, 3);
        for (int i = 0; i < 3; ++i)
            if (compare(I[i].x, xv_rat(0, 1)) <= 0) {
                char k[4] = {'I', (char)('1' + i), 0, 0};
                m_key(c, "body.inertia");
                m_str(c, "require ");
                m_str(c, k);
                m_str(c, " > 0, got ");
                m_str(c, k);
                m_str(c, " = ");
                m_value(c, &I[i]);
                sf_exit(c, SOK3_EDOMAIN);
            }
        for (int i = 0; i < 2; ++i)
            if (compare(I[i].x, I[i + 1].x) <= 0) {
                char k1[3] = {'I', (char)('1' + i), 0}, k2[3] = {'I', (char)('2' + i), 0};
                m_key(c, "body.inertia");
                m_str(c, "require I1 > I2 > I3, got ");
                m_str(c, k1);
                m_str(c, " = ");
                m_value(c, &I[i]);
                m_str(c, ", ");
                m_str(c, k2);
                m_str(c, " = ");
                m_value(c, &I[i + 1]);
                sf_exit(c, SOK3_EDOMAIN);
            }
        static const int forms[3][3] = {{1, 2, 0}, {2, 0, 1}, {0, 1, 2}};
        for (int f = 0; f < 3; ++f) {
            const int *fm = forms[f];
            if (compare(xv_add(I[fm[0]].x, I[fm[1]].x), I[fm[2]].x) < 0) {
                char k[3][3] = {
                    {'I', (char)('1' + fm[0]), 0}, {'I', (char)('1' + fm[1]), 0}, {'I', (char)('1' + fm[2]), 0}};
                m_key(c, "body.inertia");
                m_str(c, "triangle inequality ");
                m_str(c, k[0]);
                m_str(c, " + ");
                m_str(c, k[1]);
                m_str(c, " >= ");
                m_str(c, k[2]);
                m_str(c, " violated: ");
                m_value(c, &I[fm[0]]);
                m_str(c, " + ");
                m_value(c, &I[fm[1]]);
                m_str(c, " < ");
                m_value(c, &I[fm[2]]);
                sf_exit(c, SOK3_EDOMAIN);
            }
        }
        for (int i = 0; i < 3; ++i) s->inertia[i] = to_double(&I[i].x);
    }

    /* control */
    {
        const sf_node *control = section(c, root, "control");
        sval g[3];
        values(c, required(c, control, "control", "gains"), "control.gains", g, 3);
        for (int i = 0; i < 3; ++i)
            if (compare(g[i].x, xv_rat(1, 1)) == 0) {
                char k[2] = {(char)('1' + i), 0};
                m_key(c, "control.gains");
                m_str(c, "eps");
                m_str(c, k);
                m_str(c, " = ");
                m_value(c, &g[i]);
                m_str(c, " makes I");
                m_str(c, k);
                m_str(c, " (1 - eps");
                m_str(c, k);
                m_str(c, ") = 0, so H (eq. 8) is undefined");
                sf_exit(c, SOK3_EDOMAIN);
            }
        for (int i = 0; i < 3; ++i) s->gains[i] = to_double(&g[i].x);
    }

    /* initial */
    {
        const sf_node *initial = section(c, root, "initial");
        sval p[3];
        values(c, required(c, initial, "initial", "pi"), "initial.pi", p, 3);
        for (int i = 0; i < 3; ++i) s->pi0[i] = to_double(&p[i].x);
        const sf_node *q = table_get(initial, "attitude");
        if (!q) {
            s->attitude0[0] = s->attitude0[1] = s->attitude0[2] = 0;
            s->attitude0[3] = 1;
        } else {
            sval a[4];
            values(c, q, "initial.attitude", a, 4);
            xv sq = xv_rat(0, 1);
            for (int i = 0; i < 4; ++i) sq = xv_add(sq, xv_mul(a[i].x, a[i].x));
            double norm = (double)sqrtl(fabsl(sq.v));
            /* A quaternion typed with ~16 digits is accepted and made unit below. */
            if (!(fabs(norm - 1) <= 1e-12)) {
                char b[64];
                snprintf(b, sizeof b, "%.17g", norm);
                fail(c, SOK3_EDOMAIN, "initial.attitude", "require a unit quaternion, got norm ", b, END);
            }
            int unit = xv_is_rat(&sq) && rat_is(sq.a, 1, 1);
            long double scale = sqrtl(sq.v);
            for (int i = 0; i < 4; ++i) s->attitude0[i] = unit ? to_double(&a[i].x) : (double)(a[i].x.v / scale);
        }
    }

    /* run */
    {
        const sf_node *run = section(c, root, "run");
        sval dt = value(c, required(c, run, "run", "dt"), "run.dt");
        if (compare(dt.x, xv_rat(0, 1)) <= 0) {
            m_key(c, "run.dt");
            m_str(c, "require dt > 0, got ");
            m_value(c, &dt);
            sf_exit(c, SOK3_EDOMAIN);
        }
        sval te = value(c, required(c, run, "run", "t_end"), "run.t_end");
        if (compare(te.x, xv_rat(0, 1)) <= 0) {
            m_key(c, "run.t_end");
            m_str(c, "require t_end > 0, got ");
            m_value(c, &te);
            sf_exit(c, SOK3_EDOMAIN);
        }
        s->dt = to_double(&dt.x);
        s->t_end = to_double(&te.x);
        unsigned dyn =
            methods(c, run, "dynamics", dynamics_names, dynamics_bits, SOK3_METHOD_LEWIS_SIMO, &s->first_dynamics);
        unsigned att = methods(c, run, "attitude", attitude_names, attitude_bits, 0, NULL);
        s->methods = dyn | att;
        s->precisions =
            methods(c, run, "precision", precision_names, precision_bits, SOK3_SCENE_DOUBLE, NULL) | SOK3_SCENE_DOUBLE;
    }
    return SOK3_OK;
}

int sok3_scene_file_read(const char *path, sok3_scene_file *out, char *message, size_t message_size)
{
    if (message && message_size) message[0] = '\0';
    if (!path || !out) {
        if (message && message_size) snprintf(message, message_size, "sok3_scene_file_read: NULL argument");
        return SOK3_EINVAL;
    }
    sf_ctx c;
    memset(&c, 0, sizeof c);
    c.path = path;
    c.msg = message;
    c.msg_size = message_size;
    sok3_scene_file s;
    memset(&s, 0, sizeof s);
    int rc = read_scene(&c, &s);
    while (c.arena) {
        sf_block *b = c.arena;
        c.arena = b->next;
        free(b);
    }
    free(c.file);
    if (rc == SOK3_OK) *out = s;
    return rc;
}
