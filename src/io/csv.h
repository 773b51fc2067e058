/*
 * csv.h -- a strict, bounded reader for numeric CSV files with a header row.
 *
 * `cablab validate` reads a recorded acceleration from whatever a data
 * logger or a spreadsheet wrote, so the reader accepts the usual variants
 * (CRLF line ends, a UTF-8 byte order mark, quoted names and values, spaces
 * around fields, blank lines at the end, and the ';' separator with decimal
 * commas of European and Chinese loggers) and refuses everything else with a
 * message that names the line and the column.  It reads one column and,
 * when the file has one, the time column; other columns must be present
 * on every row but may hold anything.  Lines, columns and rows are bounded
 * (the limits below), so no input can make it use unbounded memory, and a
 * binary file is refused instead of being read as numbers.
 */
#ifndef CABLAB_CSV_H
#define CABLAB_CSV_H

#include <stddef.h>
#include <stdio.h>

/* A line longer than this (bytes, without its line end) is refused: a
 * numeric CSV row of even a few hundred channels fits, and a binary file or
 * a file with no line ends is caught at once. */
#define CSV_MAX_LINE 4096
/* Header names are truncated to this many bytes (with the NUL). */
#define CSV_MAX_NAME 64
/* At most this many columns: what CSV_MAX_LINE can hold with real names. */
#define CSV_MAX_COLUMNS 256
/* At most this many data rows: over half an hour at 1 kHz, and at most
 * 32 MB for the two columns read. */
#define CSV_MAX_ROWS 2000000

typedef struct CsvSeries {
    double *t;                   /* the time column, NULL when there is none */
    double *v;                   /* the chosen column */
    size_t n;                    /* rows of both */
    char column[CSV_MAX_NAME];   /* name of the chosen column */
    char time[CSV_MAX_NAME];     /* name of the time column, "" when none */
} CsvSeries;

/* Reads f to its end.  The first non-blank line names the columns; a column
 * named t, time or time_s (in any case) is the time column.  `column`
 * chooses the data column by name (the time column is refused); NULL takes the first column that is not
 * the time column and holds a number on the first data row.  Every data
 * value of the two columns must be a finite decimal number.
 *
 * Returns 0 with *out filled (at least one row; free it with csv_free), or
 * -1 with *out empty and a one-line message in err that starts with the
 * line number and a colon ("17: column 3: \"1.2.3\" is not a number"), so
 * that a caller prefixing the file name gets "measured.csv:17: ...". */
int csv_read(FILE *f, const char *column, CsvSeries *out, char *err, size_t errlen);

/* Frees the arrays and empties *s; safe on an empty or freed series. */
void csv_free(CsvSeries *s);

/* At most this many values in a table (csv_read_table): a run --csv of
 * five controllers at 1 kHz for over six minutes, 128 MB. */
#define CSV_MAX_CELLS 16000000

/* Every column of a file: the header's names, a row of units when one
 * stands right under the header (a row whose time cell is not a number,
 * as run --csv --units writes it), and the data rows, row after row. */
typedef struct CsvTable {
    int ncol, tcol;                    /* columns; the time column, -1 when none */
    char (*name)[CSV_MAX_NAME];        /* ncol each */
    char (*unit)[CSV_MAX_NAME];        /* ncol each, "" when the file has no units row */
    size_t n;                          /* data rows */
    double *v;                         /* n x ncol; an empty cell is NAN (a missing value) */
} CsvTable;

/* Reads f to its end as csv_read does (its variants and bounds, and
 * CSV_MAX_CELLS), every column; cells must be numbers or empty, and the time
 * column, when there is one, must increase.  Returns 0 with *out filled (at
 * least one row; free it with csv_table_free), or -1 with *out empty and
 * "LINE: message" in err. */
int csv_read_table(FILE *f, CsvTable *out, char *err, size_t errlen);

/* Frees the arrays and empties *t; safe on an empty or freed table. */
void csv_table_free(CsvTable *t);

/* Writes the header cell ",NAME_SUFFIX" of a CSV this program writes,
 * quoted (quotes doubled) when a controller's name would break the row. */
void csv_put_name(FILE *f, const char *name, const char *suffix);

/* Writes the text s as one cell (no separator), quoted in the same way. */
void csv_put_cell(FILE *f, const char *s);

#endif
