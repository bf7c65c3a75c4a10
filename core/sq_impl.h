/* sq_impl.h: internal to core/ -- tree building shared by the YAML reader and overrides. */
#ifndef SQ_IMPL_H
#define SQ_IMPL_H
#include "sq.h"

void sq_node_free(sq_node *n);
int sq_node_add(sq_node *parent, char *key, int kline, int kcol, sq_node *kid);
const char *sq_doc_add_file(sq_doc *d, const char *name);
int sq_yaml_parse_value(sq_doc *d, const char *text, const char *file, sq_node **out,
                        sq_error *err);
#endif
