#pragma once
// States, Links and Params to bytes and back (report section 2.1: a network split across programs
// exchanges them). QDataStream, big-endian, versioned. Layout of version 1:
//
//   quint32 magic 0x52424347 ("RBCG"), quint16 version, quint8 kind (1 State, 2 Link, 3 Param),
//   quint8 n + n bytes: model name (UTF-8), quint32 count, then count items:
//     State: qint32 neuron, double time, quint8 n, n doubles
//     Link:  qint32 from, qint32 to, quint8 n, n doubles
//     Param: qint32 neuron, quint8 n, n doubles
//
// Readers throw Error for a wrong magic, an unknown version, another kind or model, truncated
// data, trailing bytes, negative indices and non-finite numbers. Whether the indices and value
// counts fit a given network is checked by Network::setState/setLink/setParam.

#include "core/cpg/neuron.h"

#include <QByteArray>
#include <QString>
#include <vector>

namespace roombots::cpg {

/// First four bytes of every serialized block.
inline constexpr quint32 kSerializationMagic = 0x52424347;
/// Version written; readers accept this version only.
inline constexpr quint16 kSerializationVersion = 1;

/// States of neurons of model `model` to bytes.
QByteArray serializeStates(const QString& model, const std::vector<State>& states);
/// States from bytes written by serializeStates for `model`; throws Error on bad data.
std::vector<State> deserializeStates(const QByteArray& bytes, const QString& model);

/// Links of model `model` to bytes.
QByteArray serializeLinks(const QString& model, const std::vector<Link>& links);
/// Links from bytes written by serializeLinks for `model`; throws Error on bad data.
std::vector<Link> deserializeLinks(const QByteArray& bytes, const QString& model);

/// Params of model `model` to bytes.
QByteArray serializeParams(const QString& model, const std::vector<Param>& params);
/// Params from bytes written by serializeParams for `model`; throws Error on bad data.
std::vector<Param> deserializeParams(const QByteArray& bytes, const QString& model);

}  // namespace roombots::cpg
