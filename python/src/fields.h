#ifndef CAIRN_PYTHON_FIELDS_H_
#define CAIRN_PYTHON_FIELDS_H_

// Struct fields bound to Python attributes of the same name, each name written once:
//   CAIRN_PY_READONLY(summary, SolveSummary, vertices, factors);
// is summary.def_readonly("vertices", &SolveSummary::vertices); and the same for factors, in the
// order given (CAIRN_PY_READWRITE: def_readwrite). `cls` is a pybind11::class_ lvalue; at most
// 32 fields a call. A field with a docstring is bound by itself with def_readonly/def_readwrite.
#define CAIRN_PY_READONLY(cls, Type, ...) \
  CAIRN_PY_FOR_EACH_FIELD(CAIRN_PY_DEF_READONLY, cls, Type, __VA_ARGS__)
#define CAIRN_PY_READWRITE(cls, Type, ...) \
  CAIRN_PY_FOR_EACH_FIELD(CAIRN_PY_DEF_READWRITE, cls, Type, __VA_ARGS__)

#define CAIRN_PY_DEF_READONLY(cls, Type, field) cls.def_readonly(#field, &Type::field);
#define CAIRN_PY_DEF_READWRITE(cls, Type, field) cls.def_readwrite(#field, &Type::field);

// CAIRN_PY_FOR_EACH_FIELD(bind, cls, Type, f1, ..., fn): bind(cls, Type, fi) for each field, by
// picking the expansion for n arguments.
#define CAIRN_PY_FOR_EACH_FIELD(bind, cls, Type, ...)                                              \
  CAIRN_PY_PICK_FIELDS(                                                                            \
      __VA_ARGS__, CAIRN_PY_FIELDS_32, CAIRN_PY_FIELDS_31, CAIRN_PY_FIELDS_30, CAIRN_PY_FIELDS_29, \
      CAIRN_PY_FIELDS_28, CAIRN_PY_FIELDS_27, CAIRN_PY_FIELDS_26, CAIRN_PY_FIELDS_25,              \
      CAIRN_PY_FIELDS_24, CAIRN_PY_FIELDS_23, CAIRN_PY_FIELDS_22, CAIRN_PY_FIELDS_21,              \
      CAIRN_PY_FIELDS_20, CAIRN_PY_FIELDS_19, CAIRN_PY_FIELDS_18, CAIRN_PY_FIELDS_17,              \
      CAIRN_PY_FIELDS_16, CAIRN_PY_FIELDS_15, CAIRN_PY_FIELDS_14, CAIRN_PY_FIELDS_13,              \
      CAIRN_PY_FIELDS_12, CAIRN_PY_FIELDS_11, CAIRN_PY_FIELDS_10, CAIRN_PY_FIELDS_9,               \
      CAIRN_PY_FIELDS_8, CAIRN_PY_FIELDS_7, CAIRN_PY_FIELDS_6, CAIRN_PY_FIELDS_5,                  \
      CAIRN_PY_FIELDS_4, CAIRN_PY_FIELDS_3, CAIRN_PY_FIELDS_2, CAIRN_PY_FIELDS_1)                  \
  (bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_PICK_FIELDS(_1, _2, _3, _4, _5, _6, _7, _8, _9, _10, _11, _12, _13, _14, _15,     \
                             _16, _17, _18, _19, _20, _21, _22, _23, _24, _25, _26, _27, _28, _29, \
                             _30, _31, _32, expansion, ...)                                        \
  expansion
#define CAIRN_PY_FIELDS_1(bind, cls, Type, field) bind(cls, Type, field)
#define CAIRN_PY_FIELDS_2(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_1(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_3(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_2(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_4(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_3(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_5(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_4(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_6(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_5(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_7(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_6(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_8(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_7(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_9(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_8(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_10(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_9(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_11(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_10(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_12(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_11(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_13(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_12(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_14(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_13(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_15(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_14(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_16(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_15(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_17(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_16(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_18(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_17(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_19(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_18(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_20(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_19(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_21(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_20(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_22(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_21(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_23(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_22(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_24(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_23(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_25(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_24(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_26(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_25(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_27(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_26(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_28(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_27(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_29(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_28(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_30(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_29(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_31(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_30(bind, cls, Type, __VA_ARGS__)
#define CAIRN_PY_FIELDS_32(bind, cls, Type, field, ...) \
  bind(cls, Type, field) CAIRN_PY_FIELDS_31(bind, cls, Type, __VA_ARGS__)

#endif  // CAIRN_PYTHON_FIELDS_H_
