//! One error type for every transport: a stable code, a message, and where in the SiGML it
//! happened. HTTP sends it as `{"error": {code, message, line, column, sign}}`, gRPC as a
//! status with the same `signcast.v1.Error` message encoded in its details, streams as an
//! `error` event.

use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use prost::Message;
use serde::Serialize;
use signcast_proto::v1;

/// The class of an error, which decides the HTTP and gRPC status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    InvalidArgument,
    NotFound,
    TooLarge,
    Exhausted,
    Unauthenticated,
    Timeout,
    Unavailable,
    Unimplemented,
    Internal,
}

/// A structured error.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[error("{code}: {message}")]
pub struct ApiError {
    #[serde(skip)]
    pub kind: Kind,
    pub code: &'static str,
    pub message: String,
    /// 1-based line in the SiGML text, when known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub column: Option<u32>,
    /// Sign number from 0, when known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sign: Option<usize>,
}

impl ApiError {
    pub fn new(kind: Kind, code: &'static str, message: impl Into<String>) -> Self {
        Self {
            kind,
            code,
            message: message.into(),
            line: None,
            column: None,
            sign: None,
        }
    }

    pub fn invalid(message: impl Into<String>) -> Self {
        Self::new(Kind::InvalidArgument, "invalid_argument", message)
    }

    pub fn unknown_avatar(name: &str) -> Self {
        Self::new(
            Kind::NotFound,
            "unknown_avatar",
            format!("no avatar named {name:?}"),
        )
    }

    pub fn internal(message: impl Into<String>) -> Self {
        Self::new(Kind::Internal, "internal", message)
    }

    pub fn at(mut self, line: u32, column: u32) -> Self {
        self.line = Some(line);
        self.column = Some(column);
        self
    }

    pub fn in_sign(mut self, sign: usize) -> Self {
        self.sign = Some(sign);
        self
    }

    pub fn http_status(&self) -> StatusCode {
        match self.kind {
            Kind::InvalidArgument => StatusCode::BAD_REQUEST,
            Kind::NotFound => StatusCode::NOT_FOUND,
            Kind::TooLarge => StatusCode::PAYLOAD_TOO_LARGE,
            Kind::Exhausted => StatusCode::TOO_MANY_REQUESTS,
            Kind::Unauthenticated => StatusCode::UNAUTHORIZED,
            Kind::Timeout => StatusCode::GATEWAY_TIMEOUT,
            Kind::Unavailable => StatusCode::SERVICE_UNAVAILABLE,
            Kind::Unimplemented => StatusCode::NOT_IMPLEMENTED,
            Kind::Internal => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    pub fn grpc_code(&self) -> tonic::Code {
        match self.kind {
            Kind::InvalidArgument => tonic::Code::InvalidArgument,
            Kind::NotFound => tonic::Code::NotFound,
            Kind::TooLarge | Kind::Exhausted => tonic::Code::ResourceExhausted,
            Kind::Unauthenticated => tonic::Code::Unauthenticated,
            Kind::Timeout => tonic::Code::DeadlineExceeded,
            Kind::Unavailable => tonic::Code::Unavailable,
            Kind::Unimplemented => tonic::Code::Unimplemented,
            Kind::Internal => tonic::Code::Internal,
        }
    }

    pub fn to_proto(&self) -> v1::Error {
        v1::Error {
            code: self.code.to_string(),
            message: self.message.clone(),
            line: self.line.unwrap_or(0),
            column: self.column.unwrap_or(0),
            sign: self.sign.and_then(|s| i32::try_from(s).ok()).unwrap_or(-1),
        }
    }

    pub fn to_status(&self) -> tonic::Status {
        tonic::Status::with_details(
            self.grpc_code(),
            self.to_string(),
            self.to_proto().encode_to_vec().into(),
        )
    }
}

impl From<ApiError> for tonic::Status {
    fn from(e: ApiError) -> Self {
        e.to_status()
    }
}

#[derive(Serialize)]
struct Body<'a> {
    error: &'a ApiError,
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let status = self.http_status();
        let mut res = (status, axum::Json(Body { error: &self })).into_response();
        res.extensions_mut().insert(self.code);
        res
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_and_details_agree() {
        let e = ApiError::new(Kind::InvalidArgument, "invalid_sigml", "bad")
            .at(3, 7)
            .in_sign(1);
        assert_eq!(e.http_status(), StatusCode::BAD_REQUEST);
        let status = e.to_status();
        assert_eq!(status.code(), tonic::Code::InvalidArgument);
        let detail = v1::Error::decode(status.details()).unwrap();
        assert_eq!((detail.line, detail.column, detail.sign), (3, 7, 1));
        assert_eq!(detail.code, "invalid_sigml");
        let json = serde_json::to_value(Body { error: &e }).unwrap();
        assert_eq!(json["error"]["line"], 3);
        assert_eq!(json["error"]["code"], "invalid_sigml");
        let plain = ApiError::unknown_avatar("x");
        let json = serde_json::to_value(Body { error: &plain }).unwrap();
        assert!(json["error"].get("line").is_none());
        assert_eq!(plain.to_proto().sign, -1);
    }
}
